// Google Benchmark entry point for compliant_bench (the bench_*.cpp files register the benchmarks).
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();
