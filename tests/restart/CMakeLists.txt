# Checkpoints, restart, signals and blow-up detection, end to end with the
# hfdem binary (a few seconds in all).
hfdem_test(test_restart unit hfdem_lib test_restart.cpp)
add_dependencies(test_restart hfdem)
target_compile_definitions(test_restart PRIVATE HFDEM_RESTART_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
