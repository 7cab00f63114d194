// ape_bench: Google Benchmark microbenchmarks of the package (README "ape_bench").
//   ape_bench --benchmark_format=json
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();
