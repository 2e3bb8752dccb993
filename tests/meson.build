# Each area keeps its tests in its own subdirectory's meson.build.
test_env = environment()
test_env.set('SS_SOURCE_ROOT', meson.project_source_root())
test_env.set('SS_BUILD_ROOT', meson.project_build_root())
test_env.set('SS_EXE', stickslip_exe.full_path())
# Used only when built with -Db_sanitize=address,undefined (scripts/test).
test_env.set('LSAN_OPTIONS', 'print_suppressions=0:suppressions=' + meson.current_source_dir() / 'lsan.supp')
test_env.set('UBSAN_OPTIONS', 'print_stacktrace=1:halt_on_error=1')
test_env.set('ASAN_OPTIONS', 'detect_leaks=1:abort_on_error=0')
test_inc = include_directories('.')
subdir('model')
subdir('sim')
subdir('plot')
subdir('io')
subdir('report')
subdir('analysis')
subdir('cli')
subdir('hardening')
subdir('paper')
subdir('docs')

# The fuzzer's seeds and every crash it found, through the real program.
test('fuzz_inputs', find_program('bash'), args : [meson.current_source_dir() / 'fuzz' / 'run_inputs.sh'],
     suite : 'fuzz', env : test_env, timeout : 300)
