# The program: argv, signals, the readline prompt and script running.
cli_src = files('main.c', 'repl.c', 'wrap.c')
