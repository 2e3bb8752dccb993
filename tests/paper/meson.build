# Issue 6: the main job end to end (suite 'paper').
test('paper', find_program('python3'), args : [files('test_paper.py')],
     suite : 'paper', env : test_env, timeout : 900, workdir : meson.current_source_dir())
test('examples', find_program('python3'), args : [files('test_examples.py')],
     suite : 'paper', env : test_env, timeout : 900, workdir : meson.current_source_dir())
test('report_other', find_program('python3'), args : [files('test_report_other.py')],
     suite : 'paper', env : test_env, timeout : 900, workdir : meson.current_source_dir())
