# libFuzzer executables, one per target (configured with -DE2ESIM_FUZZ=ON and
# clang; tools/fuzz does both). The whole build is instrumented for coverage,
# AddressSanitizer and UndefinedBehaviorSanitizer.
foreach(target Diagram Expression Foton Design Csv Sweep Continuous Light)
  string(TOLOWER ${target} name)
  add_executable(fuzz_${name} Main.cc Targets.cc)
  target_compile_definitions(fuzz_${name} PRIVATE E2ESIM_FUZZ_TARGET=${target})
  target_link_libraries(fuzz_${name} PRIVATE e2e_primitives)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
