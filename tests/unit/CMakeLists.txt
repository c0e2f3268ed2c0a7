hfdem_test(test_engine unit hfdem_lib test_engine.cpp)
hfdem_test(test_events unit hfdem_lib test_events.cpp)
hfdem_test(test_orientation unit hfdem_lib test_orientation.cpp)
