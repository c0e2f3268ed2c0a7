# Checkpoints, restart, signals and blow-up detection, end to end with the
# hfdem binary (a few seconds in all).
hfdem_test(test_restart unit hfdem_lib test_restart.cpp)
add_dependencies(test_restart hfdem)
target_compile_definitions(test_restart PRIVATE HFDEM_RESTART_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
# Lattice-flow runs killed with SIGKILL at a chosen step and restarted (2-D and 3-D).
hfdem_test(test_restart_lattice unit hfdem_lib test_restart_lattice.cpp)
add_dependencies(test_restart_lattice hfdem)
target_compile_definitions(test_restart_lattice PRIVATE HFDEM_RESTART_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
