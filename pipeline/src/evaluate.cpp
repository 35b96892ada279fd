#include "vfit/pipeline/evaluate.hpp"

#include "vfit/core/timer.hpp"

#include "vfit/body/body_model.hpp"
#include "vfit/core/error.hpp"
#include "vfit/pipeline/metrics.hpp"
#include "vfit/sim/collider.hpp"
#include "vfit/sim/drape.hpp"
#include "vfit/sim/self_intersections.hpp"
#include "vfit/sim/untangle.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <memory>

namespace vfit::pipeline {

namespace {
double median_of(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}
/// Medians over `reps` runs of the prediction and the refinement of one body; the last results.
struct TimedRun {
  RowMatrixX3d prediction;
  refine::RefineResult refined;
  double predict_time = 0, refine_time = 0, refine_first_time = 0;
};
TimedRun time_one(const learn::Rule& rule, refine::Refiner& refiner, const RowMatrixX3d& body, int reps) {
  TimedRun t;
  std::vector<double> tp, tr;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    t.prediction = rule.predict(body);
    tp.push_back(seconds_since(t0));
  }
  for (int r = 0; r < reps; ++r) {
    t.refined = refiner.refine(body, t.prediction);
    tr.push_back(t.refined.time);
  }
  t.predict_time = median_of(tp);
  t.refine_first_time = tr.front();
  t.refine_time = median_of(tr);
  return t;
}

/// Cold timings: `reps` rounds through `bodies`, one prediction and refinement per body per
/// round, so that every call is on another body than the one before; medians per body and the
/// last results.
struct ColdRuns {
  std::vector<double> predict_time, refine_time;  // s, per body
  std::vector<RowMatrixX3d> prediction, refined;
};
ColdRuns time_cold(const learn::Rule& rule, refine::Refiner& refiner, const std::vector<RowMatrixX3d>& bodies, int reps) {
  const size_t n = bodies.size();
  std::vector<std::vector<double>> tp(n), tr(n);
  ColdRuns c;
  c.prediction.resize(n);
  c.refined.resize(n);
  for (int r = 0; r < reps; ++r)
    for (size_t k = 0; k < n; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      c.prediction[k] = rule.predict(bodies[k]);
      tp[k].push_back(seconds_since(t0));
      refine::RefineResult rr = refiner.refine(bodies[k], c.prediction[k]);
      tr[k].push_back(rr.time);
      c.refined[k] = std::move(rr.garment);
    }
  for (size_t k = 0; k < n; ++k) {
    c.predict_time.push_back(median_of(tp[k]));
    c.refine_time.push_back(median_of(tr[k]));
  }
  return c;
}
}  // namespace

double Evaluation::mean(double BodyEvaluation::*field, const std::string& c) const {
  double s = 0;
  int n = 0;
  for (const auto& b : bodies)
    if (c.empty() || b.size_class == c) {
      s += b.*field;
      ++n;
    }
  return n ? s / n : 0;
}

double Evaluation::median(double BodyEvaluation::*field) const {
  std::vector<double> v;
  for (const auto& b : bodies) v.push_back(b.*field);
  return median_of(v);
}

namespace {
/// Runs f(0 … n−1) on `threads` threads (0: every core). For the untimed measurements only: every
/// timed call of the evaluation runs before, alone on one thread.
template <class F>
void for_each_body(size_t n, int threads, F&& f) {
  tbb::task_arena arena(threads > 0 ? threads : tbb::this_task_arena::max_concurrency());
  arena.execute([&] { tbb::parallel_for(size_t{0}, n, size_t{1}, [&](size_t k) { f(k); }); });
}

/// The untangler on each refined garment, one body after another on this thread (it is timed):
/// the untangled garments, each call's time (its first intersection search included) and result.
struct Untangled {
  std::vector<RowMatrixX3d> garment;
  std::vector<sim::UntangleResult> result;
  std::vector<double> time;  // s
};
Untangled untangle_each(const std::vector<RowMatrixX3d>& refined, const RowMatrixX3i& faces,
                        const std::vector<std::unique_ptr<sim::MeshCollider>>& colliders) {
  Untangled u;
  for (size_t k = 0; k < refined.size(); ++k) {
    RowMatrixX3d U = refined[k];
    const auto t0 = std::chrono::steady_clock::now();
    u.result.push_back(sim::untangle(U, faces, {}, colliders[k].get()));
    u.time.push_back(seconds_since(t0));
    u.garment.push_back(std::move(U));
  }
  return u;
}
}  // namespace

Evaluation evaluate_rule(const learn::Rule& rule, const DrapeDataset& data, const EvaluateOptions& opt,
                         const Eigen::SparseMatrix<double>* coarse_space) {
  if (data.garments.cols() != 3 * rule.garment_vertices() || data.faces != rule.garment_faces)
    throw InputError("evaluate: the drapes (" + std::to_string(data.garments.cols() / 3) + " vertices) are not of the rule's garment (" +
                     std::to_string(rule.garment_vertices()) + " vertices)");
  const std::vector<int> test = data.rows_of("test");
  if (test.empty()) throw InputError("evaluate: the dataset has no usable test drape");
  Evaluation ev;
  ev.garment = rule.garment;
  ev.size = rule.size;
  ev.vertices = rule.garment_vertices();
  const RowMatrixX3i& body_faces = body::BodyModel::shipped().faces();
  refine::Refiner refiner(rule.garment_faces, body_faces, opt.refine, coarse_space);
  const int reps = std::max(1, opt.repeats);
  const size_t n = test.size();
  // Timed, on this thread alone: each body's repeated (warm) calls, then the untangler, then the
  // cold rounds through the bodies.
  std::vector<RowMatrixX3d> bodies, predicted, refined;
  std::vector<std::unique_ptr<sim::MeshCollider>> colliders;
  ev.bodies.resize(n);
  for (size_t k = 0; k < n; ++k) {
    const int i = test[k];
    BodyEvaluation& b = ev.bodies[k];
    b.id = data.rows[i].id;
    b.size_class = data.rows[i].size_class;
    b.pbs_time = data.rows[i].wall_time;
    bodies.push_back(data.body(i));
    TimedRun run = time_one(rule, refiner, bodies.back(), reps);
    b.predict_time = run.predict_time;
    b.refine_first_time = run.refine_first_time;
    b.refine_time = run.refine_time;
    predicted.push_back(std::move(run.prediction));
    refined.push_back(std::move(run.refined.garment));
    colliders.push_back(std::make_unique<sim::MeshCollider>(TriMesh{bodies.back(), body_faces}));
  }
  const Untangled u = untangle_each(refined, rule.garment_faces, colliders);
  const ColdRuns cold = time_cold(rule, refiner, bodies, reps);
  // Measured, untimed, on every thread: errors and counts of each body's garments.
  for_each_body(n, opt.threads, [&](size_t k) {
    BodyEvaluation& b = ev.bodies[k];
    const int i = test[k];
    const Eigen::VectorXd truth = data.garments.row(i).transpose();
    const RowMatrixX3d &pred = predicted[k], &ref = refined[k];
    const sim::MeshCollider& collider = *colliders[k];
    b.predict_cold_time = cold.predict_time[k];
    b.refine_cold_time = cold.refine_time[k];
    b.shape_error_raw = shape_error(flat(pred), truth);
    b.position_error_raw = position_error(flat(pred), truth);
    b.shape_error = shape_error(flat(ref), truth);
    b.position_error = position_error(flat(ref), truth);
    const RowMatrixX3d T = data.drape(i);
    b.inside_pbs = sim::count_penetrations(T, collider);
    b.inside_before = sim::count_penetrations(pred, collider);
    b.inside_after = sim::count_penetrations(ref, collider);
    b.edges_pbs = sim::count_edges_through(TriMesh{T, rule.garment_faces}, collider);
    b.edges_before = sim::count_edges_through(TriMesh{pred, rule.garment_faces}, collider);
    b.edges_after = sim::count_edges_through(TriMesh{ref, rule.garment_faces}, collider);
    b.self_pbs = sim::count_self_intersections(TriMesh{T, rule.garment_faces});
    b.self_before = sim::count_self_intersections(TriMesh{pred, rule.garment_faces});
    // The untangler's first search is the refined garment's count.
    b.self_after = u.result[k].pairs_before;
    b.self_untangled = u.result[k].pairs_after;
    b.untangle_time = u.time[k];
    b.edges_untangled = sim::count_edges_through(TriMesh{u.garment[k], rule.garment_faces}, collider);
    b.shape_error_untangled = shape_error(flat(u.garment[k]), truth);
  });
  return ev;
}

TimingEvaluation time_rule(const learn::Rule& rule, const std::vector<RowMatrixX3d>& bodies, const EvaluateOptions& opt,
                           const Eigen::SparseMatrix<double>* coarse_space) {
  TimingEvaluation t;
  t.vertices = rule.garment_vertices();
  t.bodies = static_cast<int>(bodies.size());
  const RowMatrixX3i& body_faces = body::BodyModel::shipped().faces();
  refine::Refiner refiner(rule.garment_faces, body_faces, opt.refine, coarse_space);
  const int reps = std::max(1, opt.repeats);
  const size_t n = bodies.size();
  // Timed, on this thread alone: the cold rounds, then the untangler on each refined garment.
  const ColdRuns cold = time_cold(rule, refiner, bodies, reps);
  std::vector<std::unique_ptr<sim::MeshCollider>> colliders;
  for (const auto& b : bodies) colliders.push_back(std::make_unique<sim::MeshCollider>(TriMesh{b, body_faces}));
  const Untangled u = untangle_each(cold.refined, rule.garment_faces, colliders);
  // Counted, untimed, on every thread.
  struct Counts {
    int inside_before = 0, inside_after = 0, edges_before = 0, edges_after = 0, self_before = 0;
  };
  std::vector<Counts> c(n);
  for_each_body(n, opt.threads, [&](size_t k) {
    const sim::MeshCollider& collider = *colliders[k];
    c[k].inside_before = sim::count_penetrations(cold.prediction[k], collider);
    c[k].inside_after = sim::count_penetrations(cold.refined[k], collider);
    c[k].edges_before = sim::count_edges_through(TriMesh{cold.prediction[k], rule.garment_faces}, collider);
    c[k].edges_after = sim::count_edges_through(TriMesh{cold.refined[k], rule.garment_faces}, collider);
    c[k].self_before = sim::count_self_intersections(TriMesh{cold.prediction[k], rule.garment_faces});
  });
  for (size_t k = 0; k < n; ++k) {
    t.predict_time += cold.predict_time[k] / n;
    t.refine_time += cold.refine_time[k] / n;
    t.inside_before += c[k].inside_before;
    t.inside_after += c[k].inside_after;
    t.edges_before += c[k].edges_before;
    t.edges_after += c[k].edges_after;
    t.self_before += c[k].self_before;
    t.self_after += u.result[k].pairs_before;  // the untangler's first search is the refined garment's count
    t.self_untangled += u.result[k].pairs_after;
    t.untangle_time += u.time[k] / n;
  }
  return t;
}

nlohmann::json to_json(const Evaluation& e) {
  nlohmann::json j = {{"garment", e.garment}, {"size", e.size}, {"vertices", e.vertices}};
  for (const auto& b : e.bodies)
    j["bodies"].push_back({{"id", b.id},
                           {"class", b.size_class},
                           {"predict_time_s", b.predict_time},
                           {"refine_time_s", b.refine_time},
                           {"refine_first_time_s", b.refine_first_time},
                           {"predict_cold_time_s", b.predict_cold_time},
                           {"refine_cold_time_s", b.refine_cold_time},
                           {"shape_error_m", b.shape_error},
                           {"position_error_m", b.position_error},
                           {"shape_error_raw_m", b.shape_error_raw},
                           {"position_error_raw_m", b.position_error_raw},
                           {"inside_pbs", b.inside_pbs},
                           {"inside_before", b.inside_before},
                           {"inside_after", b.inside_after},
                           {"edges_through_pbs", b.edges_pbs},
                           {"edges_through_before", b.edges_before},
                           {"edges_through_after", b.edges_after},
                           {"self_intersections_pbs", b.self_pbs},
                           {"self_intersections_before", b.self_before},
                           {"self_intersections_after", b.self_after},
                           {"self_intersections_untangled", b.self_untangled},
                           {"edges_through_untangled", b.edges_untangled},
                           {"shape_error_untangled_m", b.shape_error_untangled},
                           {"untangle_time_s", b.untangle_time},
                           {"pbs_time_s", b.pbs_time}});
  return j;
}

Evaluation evaluation_from_json(const nlohmann::json& j) {
  Evaluation e;
  e.garment = j.at("garment").get<std::string>();
  e.size = j.at("size").get<std::string>();
  e.vertices = j.at("vertices").get<int>();
  for (const auto& b : j.at("bodies")) {
    BodyEvaluation x;
    x.id = b.at("id").get<std::string>();
    x.size_class = b.at("class").get<std::string>();
    x.predict_time = b.at("predict_time_s").get<double>();
    x.refine_time = b.at("refine_time_s").get<double>();
    x.refine_first_time = b.at("refine_first_time_s").get<double>();
    x.predict_cold_time = b.value("predict_cold_time_s", 0.0);
    x.refine_cold_time = b.value("refine_cold_time_s", 0.0);
    x.shape_error = b.at("shape_error_m").get<double>();
    x.position_error = b.at("position_error_m").get<double>();
    x.shape_error_raw = b.at("shape_error_raw_m").get<double>();
    x.position_error_raw = b.at("position_error_raw_m").get<double>();
    x.inside_pbs = b.at("inside_pbs").get<int>();
    x.inside_before = b.at("inside_before").get<int>();
    x.inside_after = b.at("inside_after").get<int>();
    x.edges_pbs = b.value("edges_through_pbs", -1);
    x.edges_before = b.value("edges_through_before", -1);
    x.edges_after = b.value("edges_through_after", -1);
    x.self_pbs = b.value("self_intersections_pbs", -1);
    x.self_before = b.value("self_intersections_before", -1);
    x.self_after = b.value("self_intersections_after", -1);
    x.self_untangled = b.value("self_intersections_untangled", -1);
    x.edges_untangled = b.value("edges_through_untangled", -1);
    x.shape_error_untangled = b.value("shape_error_untangled_m", -1.0);
    x.untangle_time = b.value("untangle_time_s", -1.0);
    x.pbs_time = b.at("pbs_time_s").get<double>();
    e.bodies.push_back(x);
  }
  return e;
}

}  // namespace vfit::pipeline
