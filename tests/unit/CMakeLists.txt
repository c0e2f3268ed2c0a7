hfdem_test(test_engine unit hfdem_lib test_engine.cpp)
hfdem_test(test_events unit hfdem_lib test_events.cpp)
