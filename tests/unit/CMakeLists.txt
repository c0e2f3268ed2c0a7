hfdem_test(test_engine unit hfdem_lib test_engine.cpp)
hfdem_test(test_events unit hfdem_lib test_events.cpp)
hfdem_test(test_orientation unit hfdem_lib test_orientation.cpp)
hfdem_test(test_si_format unit hfdem_base test_si_format.cpp)
# The console of the app (its sources are not in a library).
hfdem_test(test_console unit hfdem_lib test_console.cpp ${PROJECT_SOURCE_DIR}/src/app/progress.cpp)
