sim_src += files('sim_integrator.c', 'sim_series.c', 'sim_nvfast.c', 'sim_lu.c', 'sim_radau.c',
  'sim_turns.c')
