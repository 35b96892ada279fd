// Pattern-stage timings: loading and meshing the study's garments at their default resolution.
#include "vfit/core/paths.hpp"
#include "vfit/patterns/panel_mesh.hpp"

#include <benchmark/benchmark.h>

using namespace vfit::patterns;

static void BM_Pattern_Load(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(load_pattern(vfit::pattern_dir() / "tshirt.json", "XL").panels.size());
}
BENCHMARK(BM_Pattern_Load)->Unit(benchmark::kMillisecond);

static void BM_Pattern_MeshTshirtXL(benchmark::State& state) {
  const Pattern p = load_pattern(vfit::pattern_dir() / "tshirt.json", "XL");
  int n = 0;
  for (auto _ : state) n = mesh_pattern(p).num_vertices();
  state.counters["vertices"] = n;
}
BENCHMARK(BM_Pattern_MeshTshirtXL)->Unit(benchmark::kMillisecond);

static void BM_Pattern_MeshDressM(benchmark::State& state) {
  const Pattern p = load_pattern(vfit::pattern_dir() / "dress.json", "M");
  int n = 0;
  for (auto _ : state) n = mesh_pattern(p).num_vertices();
  state.counters["vertices"] = n;
}
BENCHMARK(BM_Pattern_MeshDressM)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
