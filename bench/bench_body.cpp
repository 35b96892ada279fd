// Body-stage timings: building one body from sliders, measuring it, and fitting one to a
// shopper's measurements (single thread).
#include "vfit/body/body_fit.hpp"
#include "vfit/body/body_model.hpp"
#include "vfit/body/measurements.hpp"
#include "vfit/core/paths.hpp"

#include <benchmark/benchmark.h>

using namespace vfit::body;

static void BM_Body_LoadModel(benchmark::State& state) {
  for (auto _ : state) {
    BodyModel m(vfit::data_dir() / "makehuman");
    benchmark::DoNotOptimize(m.faces().data());
  }
}
BENCHMARK(BM_Body_LoadModel)->Unit(benchmark::kMillisecond);

static void BM_Body_Build(benchmark::State& state) {
  const auto& model = BodyModel::shipped();
  BodyParams p;
  p.weight = 0.7;
  p.height = 0.6;
  p.breast_size = 0.6;
  p.measure_slider("waist-circ") = 0.2;
  for (auto _ : state) benchmark::DoNotOptimize(model.build(p).skin.V.data());
}
BENCHMARK(BM_Body_Build)->Unit(benchmark::kMillisecond);

static void BM_Body_Measure(benchmark::State& state) {
  const auto& model = BodyModel::shipped();
  const Body b = model.build({});
  for (auto _ : state) benchmark::DoNotOptimize(measure(b, model).bust);
}
BENCHMARK(BM_Body_Measure)->Unit(benchmark::kMillisecond);

static void BM_Body_FitFromMeasurements(benchmark::State& state) {
  const FitTargets t{1.60, 0.84, 0.66, 0.92};
  for (auto _ : state) benchmark::DoNotOptimize(fit_body(t).max_residual);
}
BENCHMARK(BM_Body_FitFromMeasurements)->Unit(benchmark::kMillisecond)->Iterations(5);

BENCHMARK_MAIN();
