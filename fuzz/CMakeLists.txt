# libFuzzer targets (HFDEM_FUZZ=ON; use the `fuzz` preset: clang++, see
# README "Fuzzing"). The project's libraries get libFuzzer's coverage
# instrumentation here; the sanitizers come from HFDEM_SANITIZE, which the
# preset turns on, so that every library and test of this build is
# instrumented alike.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "HFDEM_FUZZ needs clang (libFuzzer): configure with the 'fuzz' preset "
                      "(scripts/install-fuzz-deps.sh installs clang and its runtime)")
endif()
if(NOT HFDEM_SANITIZE)
  message(FATAL_ERROR "HFDEM_FUZZ needs HFDEM_SANITIZE=ON (AddressSanitizer + UBSan); use the 'fuzz' preset")
endif()

foreach(lib hfdem_base hfdem_flow hfdem_lib)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

add_executable(fuzz_case_loader fuzz_case_loader.cpp)
target_compile_options(fuzz_case_loader PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_case_loader PRIVATE -fsanitize=fuzzer)
target_link_libraries(fuzz_case_loader PRIVATE hfdem_lib hfdem_warnings)
set_target_properties(fuzz_case_loader PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# Regression: every seed and malformed case runs through the target once
# (no mutation); a crash or a sanitizer report fails the test.
add_test(NAME fuzz_case_loader_corpus
         COMMAND fuzz_case_loader -runs=0 -rss_limit_mb=4096
                 ${PROJECT_SOURCE_DIR}/cases ${PROJECT_SOURCE_DIR}/tests/cli/malformed
                 ${CMAKE_CURRENT_SOURCE_DIR}/seeds)
set_tests_properties(fuzz_case_loader_corpus PROPERTIES LABELS fuzz)
