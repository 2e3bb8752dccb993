# The command layer: one file per family, plus the executor and helpers.
# A new family adds its file here and one line in registry.c (see cmd.h).
cmd_src += files('session.c', 'lex.c', 'exec.c', 'registry.c', 'complete.c',
                 'core.c', 'journal.c', 'params.c', 'run.c', 'results.c',
                 'outfile.c', 'friction.c', 'control.c',
                 'analysis.c', 'charcmd.c', 'cyclecmd.c', 'sweepcmd.c', 'sweepout.c',
                 'fatiguecmd.c', 'emit.c', 'opts.c',
                 'branch.c', 'branchhopf.c', 'branchopts.c', 'cyclebranch.c', 'onset.c',
                 'plot.c', 'plot_util.c', 'plot_run.c', 'plot_law.c', 'plot_sweep.c',
                 'plot_map.c', 'plot_branch.c',
                 'report.c',
                 'merge.c', 'basin.c', 'follow.c')
# The commit built, for the build id in sharded files (merge checks it).
cmd_src += vcs_tag(command : ['git', '-C', meson.project_source_root(), 'describe', '--always',
                              '--dirty', '--abbrev=12'],
                   input : 'buildinfo.c.in', output : 'buildinfo.c',
                   fallback : 'no git')
