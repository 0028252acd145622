# libFuzzer targets (clang only; scripts/fuzz.sh builds and runs them, without
# LibTorch, whose headers clang 14 cannot compile in C++20). The whole tree is
# built with -fsanitize=fuzzer-no-link,address,undefined (the top-level
# CMakeLists adds it when WINGMAN_FUZZ is on); these link libFuzzer's main.
foreach(target config specs model)
  add_executable(wingman_fuzz_${target} ${target}_fuzz.cc)
  target_link_options(wingman_fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(wingman_fuzz_config PRIVATE wingman::config)
target_link_libraries(wingman_fuzz_specs PRIVATE wingman_cli)
target_link_libraries(wingman_fuzz_model PRIVATE wingman::rl_core)
