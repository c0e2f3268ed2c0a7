hfdem_test(test_coupling_laws unit hfdem_lib test_coupling_laws.cpp)
hfdem_test(test_coupled verification hfdem_lib test_coupled.cpp)
