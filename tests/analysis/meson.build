# tests of src/analysis
foreach t : ['characteristic', 'equilibria', 'fatigue', 'cycle', 'orbit', 'sweep', 'branch',
             'attractor']
  test('analysis_' + t,
       executable('test_analysis_' + t, 'test_' + t + '.c', dependencies : stickslip_dep,
                  include_directories : test_inc),
       suite : 'analysis', env : test_env, timeout : t == 'attractor' ? 180 : 60)
endforeach

# Benchmark (not a test): times sweeps on 1 and 2 threads.
bench_sweep = executable('bench_sweep', 'bench_sweep.c', dependencies : stickslip_dep)

# Benchmark (not a test): periodic orbits by shooting against a transient.
bench_orbit = executable('bench_orbit', 'bench_orbit.c', dependencies : stickslip_dep)
