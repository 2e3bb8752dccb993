project('stickslip', 'c',
  version : '0.1.0',
  license : 'MIT',
  meson_version : '>= 0.63',
  default_options : ['c_std=c17', 'warning_level=2', 'werror=true',
                     'buildtype=debugoptimized', 'b_ndebug=if-release'])

cc = meson.get_compiler('c')
add_project_arguments('-D_POSIX_C_SOURCE=200809L', '-D_DEFAULT_SOURCE', language : 'c')

m_dep = cc.find_library('m')
# SUNDIALS through the CMake package config it installs (Debian ships no
# pkg-config file); its targets carry the include and link flags, among them
# MPI's, which SUNDIALS 7's headers include when it was built with MPI.
# src/sim/sim_sundials_compat.h covers the 6.4 / 7.x differences.
sundials_min = '6.4'
sundials_modules = ['SUNDIALS::cvode', 'SUNDIALS::nvecserial', 'SUNDIALS::sunlinsoldense',
                    'SUNDIALS::sunmatrixdense']
sundials_dep = dependency('SUNDIALS', method : 'cmake', modules : sundials_modules,
                          required : false)
if not sundials_dep.found()
  error('SUNDIALS (CVODE, >= ' + sundials_min + ') not found through its CMake package ' +
        'config (SUNDIALSConfig.cmake): install cmake and the SUNDIALS development ' +
        'files (Debian/Ubuntu: libsundials-dev), or point CMAKE_PREFIX_PATH at the ' +
        'SUNDIALS install; meson-logs/meson-log.txt has the details')
endif
# The version the compiler sees (the header), not only what CMake reports.
sundials_version = cc.get_define('SUNDIALS_VERSION',
  prefix : '#include <sundials/sundials_config.h>', dependencies : sundials_dep).strip('"')
if sundials_version == ''
  error('SUNDIALS was found by CMake, but sundials/sundials_config.h does not compile ' +
        'with its flags; meson-logs/meson-log.txt has the compiler\'s message')
endif
if sundials_version.version_compare('< ' + sundials_min)
  error('SUNDIALS ' + sundials_version + ' found; stickslip needs ' + sundials_min +
        ' or newer (Debian 12 and Ubuntu 24.04 ship 6.4, Debian 13 ships 7.1)')
endif
message('SUNDIALS ' + sundials_version)
sundials_deps = [sundials_dep]
gsl_dep = dependency('gsl')
cairo_dep = dependency('cairo')
pango_dep = dependency('pangocairo')
zlib_dep = dependency('zlib')
readline_dep = dependency('readline')
thread_dep = dependency('threads')

inc = include_directories('include')
# The layers' private headers, for the layer above that needs them (the
# program's cli uses the command layer's cmd.h) and for white-box tests.
cmd_inc = include_directories('src/cmd')
sim_inc = include_directories('src/sim')
analysis_inc = include_directories('src/analysis')
plot_inc = include_directories('src/plot')

# Each layer's meson.build appends to these lists.
base_src = []
model_src = []
sim_src = []
analysis_src = []
plot_src = []
io_src = []
report_src = []
subdir('src/base')
subdir('src/model')
subdir('src/sim')
subdir('src/analysis')
subdir('src/plot')
subdir('src/io')
subdir('src/report')

# One static library a layer, each with only what it uses, so that a program
# using the model does not link SUNDIALS, and one using the analysis does not
# link cairo and pango.  The plot layer's figures of results (compose_*.c)
# draw the analysis' results (and use its friction curve and construction), so
# it links the analysis; the analysis does not link the plot layer.
base_lib = static_library('stickslip-base', base_src, include_directories : inc,
  dependencies : [m_dep])
base_dep = declare_dependency(link_with : base_lib, include_directories : inc,
  dependencies : [m_dep])
model_lib = static_library('stickslip-model', model_src, include_directories : inc,
  dependencies : [base_dep, gsl_dep])
model_dep = declare_dependency(link_with : model_lib, include_directories : inc,
  dependencies : [base_dep, gsl_dep])
# no fused multiply-adds in the sim layer: src/sim/sim_nvfast.c must round as
# SUNDIALS' serial vector does (clang fuses by default where the target has FMA)
sim_lib = static_library('stickslip-sim', sim_src, include_directories : inc,
  c_args : cc.get_supported_arguments('-ffp-contract=off'),
  dependencies : [model_dep, sundials_deps])
sim_dep = declare_dependency(link_with : sim_lib, dependencies : [model_dep, sundials_deps])
analysis_lib = static_library('stickslip-analysis', analysis_src, include_directories : inc,
  dependencies : [sim_dep, gsl_dep, thread_dep])
analysis_dep = declare_dependency(link_with : analysis_lib,
  dependencies : [sim_dep, gsl_dep, thread_dep])
plot_lib = static_library('stickslip-plot', plot_src, include_directories : inc,
  dependencies : [analysis_dep, cairo_dep, pango_dep, zlib_dep])
plot_dep = declare_dependency(link_with : plot_lib,
  dependencies : [analysis_dep, cairo_dep, pango_dep, zlib_dep])
# Files in and out (JSON, CSV, the report's Markdown and HTML) and the file
# formats of the analysis' results (sweepfile.h: a sweep's CSV and JSON, its
# shards read back and merged; resultfile.h, fmt_*.c: the other results): it
# links the analysis for the result types; the analysis does not link it.
io_lib = static_library('stickslip-io', io_src, include_directories : inc,
  dependencies : [analysis_dep])
io_dep = declare_dependency(link_with : io_lib, dependencies : [analysis_dep])
# The report (Markdown and HTML) composed from the analysis' results, written
# with the io layer's document writer; it also holds the paper's printed
# construction.  No cairo: the figures come in as files.
report_lib = static_library('stickslip-report', report_src, include_directories : inc,
  dependencies : [analysis_dep, io_dep])
report_dep = declare_dependency(link_with : report_lib, dependencies : [analysis_dep, io_dep])
# All the layers: the program, the command layer's tests and the fuzzer.
stickslip_dep = declare_dependency(dependencies : [analysis_dep, plot_dep, io_dep, report_dep])

cmd_src = []
subdir('src/cmd')
subdir('src/cli')

# The shipped drive descriptions: installed beside the program, and found in
# the source tree by a program run from the build tree.
install_subdir('share/drives', install_dir : get_option('datadir') / 'stickslip')
stickslip_exe = executable('stickslip', cmd_src + cli_src,
  include_directories : cmd_inc,
  dependencies : [stickslip_dep, readline_dep],
  install : true)

# The manual page and the command reference are written from the command table
# (stickslip --print-reference man|md): `meson compile -C build reference` writes them
# into doc/ again, and the test cli_reference fails when the checked-in ones differ.
install_man('doc/stickslip.1')
run_target('reference',
  command : [find_program('sh'), '-c',
             '"$1" --print-reference md > "$2/doc/commands.md" && ' +
             '"$1" --print-reference man > "$2/doc/stickslip.1"',
             'sh', stickslip_exe, meson.project_source_root()])

subdir('tests')
if get_option('fuzz')
  subdir('tests/fuzz')
endif
