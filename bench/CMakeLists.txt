add_executable(compliant_bench bench_main.cpp)
