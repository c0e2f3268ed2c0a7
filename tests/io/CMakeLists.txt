hfdem_test(test_case_reader unit hfdem_base test_case_reader.cpp)
