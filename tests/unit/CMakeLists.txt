hfdem_test(test_engine unit hfdem_lib test_engine.cpp)
