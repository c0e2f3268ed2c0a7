hfdem_test(test_lattice_geometry unit hfdem_lib test_lattice_geometry.cpp)
hfdem_test(test_lattice_flow unit hfdem_lib test_lattice_flow.cpp)
target_include_directories(test_lattice_flow PRIVATE ${PROJECT_SOURCE_DIR}/tests)
# The hydraulic-fracture verifications take minutes: label long (make test-long).
hfdem_test(test_lattice_verification long hfdem_lib test_lattice_verification.cpp)
set_tests_properties(${test_lattice_verification_TESTS} PROPERTIES TIMEOUT 3600)
target_include_directories(test_lattice_verification PRIVATE ${PROJECT_SOURCE_DIR}/tests)
