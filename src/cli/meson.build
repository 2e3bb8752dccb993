# The program: argv, signals, the readline prompt and script running.
cli_src = files('cli_main.c', 'cli_repl.c', 'cli_wrap.c', 'cli_term.c')
