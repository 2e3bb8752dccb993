plot_src += files('plot_figure.c', 'plot_ticks.c', 'plot_decimate.c', 'plot_render.c', 'plot_output.c', 'plot_png.c',
  'plot_compose_text.c', 'plot_compose_run.c', 'plot_compose_rundrive.c', 'plot_compose_runs.c', 'plot_compose_sweeps.c', 'plot_compose_branches.c', 'plot_compose_law.c', 'plot_compose_sweep.c', 'plot_compose_map.c',
  'plot_compose_branch.c', 'plot_compose_mult.c', 'plot_compose_fit.c', 'plot_termimg.c')
