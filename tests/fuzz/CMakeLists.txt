# libFuzzer targets (preset fuzz, Debian's clang): one per file. The libraries
# are built with -fsanitize=fuzzer-no-link (coverage) plus ASan and UBSan; the
# targets link libFuzzer's main. tests/fuzz/run_fuzz.sh runs them on their
# seed corpora in tests/fuzz/corpus/<target>/.
function(spacs_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

spacs_fuzz_target(fuzz_host_batch spacs::bridge)
spacs_fuzz_target(fuzz_tcp_frame spacs::bridge)
spacs_fuzz_target(fuzz_offset_log spacs::bridge)
spacs_fuzz_target(fuzz_scenario spacs::plant spacs::plant_sim spacs::controller)
spacs_fuzz_target(fuzz_aircraft spacs::plant)
