#pragma once
/// \file evaluate.hpp
/// Table 1 of the original study for one rule: on every test body of its drape dataset, the
/// time of the garment prediction (body mesh in memory → garment vertices), the time of the
/// penetration removal, and the position and shape errors against the PBS drape (metrics.hpp),
/// before and after refinement, with penetrations counted by the independent winding-number
/// test. Times are medians over `repeats` runs on one thread, with nothing else of the evaluation
/// running beside them (its untimed counts come after, on EvaluateOptions::threads).
#include "vfit/learn/rule.hpp"
#include "vfit/pipeline/drape_dataset.hpp"
#include "vfit/refine/refiner.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace vfit::pipeline {

struct EvaluateOptions {
  int repeats = 21;
  refine::RefineOptions refine;
  /// Threads for the untimed measurements (errors, counts of penetrations, edges through the body
  /// and self-intersections), 0: every core. Every timed call (prediction, refinement, the
  /// untangler) runs before them, one at a time on the calling thread.
  int threads = 0;
};

struct BodyEvaluation {
  std::string id, size_class;
  double predict_time = 0, refine_time = 0;  ///< s, medians of `repeats` calls on this body in a row (warm)
  double refine_first_time = 0;              ///< s, the first refinement of this body (hints from the previous body)
  /// s, medians over `repeats` rounds through the test bodies, one call per body per round, so
  /// that every call is on another body than the one before (cold: what a user waits for)
  double predict_cold_time = 0, refine_cold_time = 0;
  double shape_error = 0, position_error = 0;          ///< m, after refinement
  double shape_error_raw = 0, position_error_raw = 0;  ///< m, the prediction before refinement
  int inside_pbs = 0, inside_before = 0, inside_after = 0;  ///< vertices inside the body (winding number)
  /// garment edges through the body surface (sim::count_edges_through): PBS, learned, refined
  int edges_pbs = 0, edges_before = 0, edges_after = 0;
  /// intersecting triangle pairs of the garment (sim::count_self_intersections): PBS, learned, refined
  int self_pbs = 0, self_before = 0, self_after = 0;
  /// The refined garment untangled (sim/untangle.hpp, kept out of the body): its self-intersecting
  /// pairs and edges through the body, its shape error (m) and the untangler's time (s, one call,
  /// its first intersection search included)
  int self_untangled = 0, edges_untangled = 0;
  double shape_error_untangled = 0, untangle_time = 0;
  double pbs_time = 0;                       ///< s, wall time of the PBS drape of this body
};

struct Evaluation {
  std::string garment, size;
  int vertices = 0;
  std::vector<BodyEvaluation> bodies;
  /// Mean over the bodies of `field`, optionally over one size class only.
  double mean(double BodyEvaluation::*field, const std::string& size_class = {}) const;
  double median(double BodyEvaluation::*field) const;
};

/// Throws InputError when the dataset has no usable test drape or does not match the rule.
/// With `coarse_space`, the two-level refinement (refiner.hpp) is used and timed.
Evaluation evaluate_rule(const learn::Rule& rule, const DrapeDataset& data, const EvaluateOptions& options = {},
                         const Eigen::SparseMatrix<double>* coarse_space = nullptr);

/// Timing only (no reference drape), e.g. of a rule carried to the pattern's full resolution:
/// median prediction and refinement times per body, averaged over `bodies`, and the vertices
/// inside the bodies (winding number) before and after refinement, summed.
struct TimingEvaluation {
  int vertices = 0, bodies = 0;
  double predict_time = 0, refine_time = 0;  ///< s, cold (each call on another body than the last), medians per body, mean
  int inside_before = 0, inside_after = 0;
  int edges_before = 0, edges_after = 0;  ///< garment edges through the body, summed
  int self_before = 0, self_after = 0;    ///< self-intersecting triangle pairs, summed
  int self_untangled = 0;                 ///< the same after the untangler (sim/untangle.hpp), summed
  double untangle_time = 0;               ///< s, the untangler on a refined garment, mean
};
/// With `coarse_space`, the two-level refinement (refiner.hpp) is timed.
TimingEvaluation time_rule(const learn::Rule& rule, const std::vector<RowMatrixX3d>& bodies, const EvaluateOptions& options = {},
                           const Eigen::SparseMatrix<double>* coarse_space = nullptr);

nlohmann::json to_json(const Evaluation& e);
Evaluation evaluation_from_json(const nlohmann::json& j);

}  // namespace vfit::pipeline
