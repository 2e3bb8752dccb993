# tests of src/cli and src/cmd (suite 'cli').  The python tests use only the
# standard library; they find the program through SS_EXE (tests/meson.build).
py = find_program('python3')
foreach t : ['errors', 'scripts', 'golden', 'pty', 'plot', 'analysis', 'usability', 'branch', 'laws',
           'merge', 'merge_basin', 'basin', 'save', 'drive', 'fit', 'fit_history', 'options', 'reference', 'files',
           'width', 'termimg', 'results', 'switch', 'drive_analysis', 'vehicle',
           'drive_cycle', 'drive_oscillator', 'drive_run', 'drive_basin', 'drive_cmds',
           'drive_named', 'named_kinds']
  test('cli_' + t, py, args : [files('test_' + t + '.py')],
       suite : 'cli', env : test_env, timeout : t in ['basin', 'switch'] ? 240 : 120,
       workdir : meson.current_source_dir())
endforeach

# help runs every example of every command (branch onset's among them: longer)
test('cli_help', py, args : [files('test_help.py')],
     suite : 'cli', env : test_env, timeout : 180,
     workdir : meson.current_source_dir())

# branch onset, plot onset and save of every branch form (several onset rows: longer)
test('cli_onset', py, args : [files('test_onset.py')],
     suite : 'cli', env : test_env, timeout : 600,
     workdir : meson.current_source_dir())

# branch pd through the command line: its table, CSV, JSON, stop F,B replayed, bad input
test('cli_branch_pd', py, args : [files('test_branch_pd.py')],
     suite : 'cli', env : test_env, timeout : 300,
     workdir : meson.current_source_dir())

# save after Ctrl-C at the prompt: an interrupted run, basin and onset replayed (longer)
test('cli_save_partial', py, args : [files('test_save_partial.py')],
     suite : 'cli', env : test_env, timeout : 300,
     workdir : meson.current_source_dir())

# The HTML report in headless Chromium (Debian package chromium): longer, the
# report runs three 10 s transients and the screenshots are compared in Python.
test('cli_report_browser', py, args : [files('test_report_browser.py')],
     suite : 'cli', env : test_env, timeout : 300,
     workdir : meson.current_source_dir())

# Unit tests of the tokenizer's exact inverse, number formatting, suggestions
# and the command table, linked against the command layer itself.
test('cli_units',
     executable('test_cli_units', 'test_units.c', cmd_src,
                dependencies : stickslip_dep, include_directories : [test_inc, cmd_inc]),
     suite : 'cli', env : test_env, timeout : 60)

# Golden images of the real plot commands on the paper's case
# (SS_UPDATE_GOLDENS=1 rewrites tests/cli/golden-figures/; look at them first).
test('cli_plot_golden', py, args : [files('test_plot_golden.py')],
     suite : 'cli', env : test_env, timeout : 300,
     workdir : meson.current_source_dir())

# A figure in a real terminal: xterm -ti vt340 (sixel) under Xvfb, the prompt
# typed into it, a screenshot (xwd) compared with plot save's PNG; skips
# (exit 77) where Xvfb, xterm or xwd are missing or cannot start (Debian
# packages xvfb, xterm, x11-apps or xwd: scripts/debian-packages.txt).
test('cli_xterm', py, args : [files('test_xterm.py')],
     suite : 'cli', env : test_env, timeout : 120,
     workdir : meson.current_source_dir())
