# The command layer: one file per family, plus the executor and helpers.
# A new family adds its file here and one line in registry.c (see cmd.h).
cmd_src += files('session.c', 'lex.c', 'exec.c', 'registry.c', 'complete.c',
                 'core.c', 'params.c', 'run.c', 'results.c',
                 'outfile.c', 'analysis.c', 'branch.c', 'cyclebranch.c', 'plot.c', 'report.c',
                 'basin.c')
