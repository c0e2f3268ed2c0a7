# Benchmarks are part of the hfdem executable (`hfdem bench ...`, sources
# bench/bench_*.cpp, compiled into src/CMakeLists.txt's target).
