# tests of src/model
foreach t : ['friction', 'jacobian', 'params', 'atomic', 'law_par']
  test(t, executable('test_' + t, 'test_' + t + '.c', dependencies : model_dep,
                     include_directories : test_inc),
       suite : 'model', env : test_env)
endforeach
# Drive descriptions: the shipped drives of share/drives, errors, modes.
test('drive', executable('test_drive', 'test_drive.c', dependencies : model_dep,
                         include_directories : test_inc),
     args : [meson.project_source_root() / 'share' / 'drives'], suite : 'model', env : test_env)
# The equations of any description against the paper's own, finite differences
# and the power balance.
test('system', executable('test_system', 'test_system.c', dependencies : model_dep,
                          include_directories : test_inc),
     args : [meson.project_source_root() / 'share' / 'drives'], suite : 'model', env : test_env)
# The vehicle's motion, shared converters and the slip controller per
# converter (issue 24): Jacobians, power balance, the paper's controller.
test('motion', executable('test_motion', 'test_motion.c', dependencies : model_dep,
                          include_directories : test_inc),
     args : [meson.project_source_root() / 'share' / 'drives'], suite : 'model', env : test_env)
