hfdem_test(test_engine unit hfdem_lib test_engine.cpp)
hfdem_test(test_genesis unit hfdem_lib test_genesis.cpp)
