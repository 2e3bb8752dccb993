sim_src += files('sim.c', 'series.c', 'nvfast.c', 'lu.c', 'radau.c')
