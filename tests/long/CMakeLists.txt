# Long validation runs (label `long`): `make test-long` or `ctest --preset long`.
hfdem_test(test_paper_case long hfdem_lib test_paper_case.cpp)
add_dependencies(test_paper_case hfdem)
set_tests_properties(${test_paper_case_TESTS} PROPERTIES TIMEOUT 3600)
hfdem_test(test_orientation_long long hfdem_lib test_orientation_long.cpp)
set_tests_properties(${test_orientation_long_TESTS} PROPERTIES TIMEOUT 3600)
hfdem_test(test_rock_pack long hfdem_lib test_rock_pack.cpp)
add_dependencies(test_rock_pack hfdem)
set_tests_properties(${test_rock_pack_TESTS} PROPERTIES TIMEOUT 1800)
