# The libFuzzer target (meson setup build-fuzz -Dfuzz=true, with clang).
fuzz_script = executable('fuzz_script', 'fuzz_script.c', cmd_src,
  include_directories : cmd_inc,
  dependencies : stickslip_dep,
  link_args : ['-fsanitize=fuzzer'])
