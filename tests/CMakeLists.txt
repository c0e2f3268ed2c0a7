include(GoogleTest)
# hfdem_test(NAME LABEL LIB source...) : one GoogleTest executable linked to LIB
# (hfdem_flow for flow-only tests, hfdem_lib for the rest), its tests labelled.
function(hfdem_test name label lib)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ${lib} GTest::gtest GTest::gtest_main hfdem_warnings)
  target_compile_definitions(${name} PRIVATE HFDEM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

file(GLOB _test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(d ${_test_dirs})
  if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
