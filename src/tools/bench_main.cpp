// ape_bench: Google Benchmark microbenchmarks of the package (SPEC §6).
//   ape_bench --benchmark_format=json
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();
