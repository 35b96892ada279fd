// Prediction and refinement timings of a rule on its test bodies, at the rule's own mesh and
// carried to the pattern's full resolution (pipeline/upsample.hpp), with the refinement's time
// split (nearest body points / factorisation / solves). One thread.
//
//   build/bench/bench_predict --rule out/table1/rules/tshirt-XL.rule --drapes out/table1/drapes/tshirt-XL [--repeats 21]
#include "vfit/core/blas_threads.hpp"
#include "vfit/body/body_model.hpp"
#include "vfit/core/paths.hpp"
#include "vfit/learn/rule.hpp"
#include "vfit/pipeline/drape_dataset.hpp"
#include "vfit/pipeline/upsample.hpp"
#include "vfit/refine/refiner.hpp"
#include "vfit/sim/garment.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

using namespace vfit;

namespace {
double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}
void run(const char* label, const learn::Rule& rule, const std::vector<RowMatrixX3d>& bodies, int reps,
         const Eigen::SparseMatrix<double>* coarse_space = nullptr) {
  refine::Refiner refiner(rule.garment_faces, body::BodyModel::shipped().faces(), {}, coarse_space);
  std::vector<double> tp, tr, tq, tf, ts;
  int active = 0, inside_before = 0, inside_after = 0;
  for (const auto& b : bodies) {
    std::vector<double> p, r, q, f, s;
    RowMatrixX3d pred;
    for (int k = 0; k < reps; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      pred = rule.predict(b);
      p.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    refine::RefineResult rr;
    for (int k = 0; k < reps; ++k) {
      rr = refiner.refine(b, pred);
      r.push_back(rr.time);
      q.push_back(rr.time_proximity);
      f.push_back(rr.time_factor);
      s.push_back(rr.time_solve);
    }
    tp.push_back(median(p));
    tr.push_back(median(r));
    tq.push_back(median(q));
    tf.push_back(median(f));
    ts.push_back(median(s));
    active += rr.active;
    inside_before += rr.inside_before;
    inside_after += rr.inside_after;
  }
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return s / static_cast<double>(v.size());
  };
  std::printf("%-34s %7d vertices: predict %.3f ms, refine %.2f ms (nearest points %.2f, factorise %.2f, solve %.2f); "
              "per body %.0f pushed, inside %.0f -> %.0f\n",
              label, rule.garment_vertices(), 1000 * mean(tp), 1000 * mean(tr), 1000 * mean(tq), 1000 * mean(tf), 1000 * mean(ts),
              double(active) / bodies.size(), double(inside_before) / bodies.size(), double(inside_after) / bodies.size());
}
}  // namespace

int main(int argc, char** argv) {
  set_blas_threads(1);
  std::string rule_file, drapes;
  int reps = 21;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--rule")) rule_file = argv[i + 1];
    else if (!std::strcmp(argv[i], "--drapes")) drapes = argv[i + 1];
    else if (!std::strcmp(argv[i], "--repeats")) reps = std::stoi(argv[i + 1]);
  }
  if (rule_file.empty() || drapes.empty()) {
    std::fprintf(stderr, "usage: bench_predict --rule RULE --drapes DRAPES_DIR [--repeats N]\n");
    return 2;
  }
  try {
    const learn::Rule rule = learn::read_rule(rule_file);
    const auto data = pipeline::read_drape_dataset(drapes);
    std::vector<RowMatrixX3d> bodies;
    for (int k : data.rows_of("test")) bodies.push_back(data.body(k));
    run((rule.garment + "-" + rule.size + " (as trained)").c_str(), rule, bodies, reps);
    const double edge = data.garment.value("edge_length_m", 0.0);
    if (edge > 0) {
      std::filesystem::path pattern = data.garment.at("pattern").get<std::string>();
      if (!std::filesystem::exists(pattern)) pattern = pattern_dir() / pattern.filename();
      const auto coarse = sim::make_garment(pattern, rule.size, edge), fine = sim::make_garment(pattern, rule.size, 0);
      const auto U = pipeline::welded_upsampling_matrix(coarse, fine);
      const learn::Rule fr = pipeline::upsample_rule(rule, U, fine.welded_faces);
      run((rule.garment + "-" + rule.size + " (full res, direct)").c_str(), fr, bodies, reps);
      run((rule.garment + "-" + rule.size + " (full res, two-level)").c_str(), fr, bodies, reps, &U);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_predict: %s\n", e.what());
    return 1;
  }
  return 0;
}
