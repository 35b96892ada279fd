#pragma once
/// \file body_dataset.hpp
/// The body dataset of the study: 81 female bodies, 27 per size class S / M / L (see
/// size_chart.hpp), 24 training + 3 test per class, deterministic from a seed.
///
/// Sampling: sliders are drawn from the ranges in `SliderRanges` with a seeded mt19937_64,
/// each candidate is measured, classified by bust girth and kept while its class still needs
/// bodies, its height lies in the accepted band and its hips in the class's chart range (widened
/// by `hips_margin`); candidates are drawn in fixed-size batches
/// and measured in parallel, then accepted in draw order, so the result does not depend on the
/// number of threads. In each class, the test bodies are a seeded random choice.
#include "vfit/body/body_model.hpp"
#include "vfit/body/measurements.hpp"
#include "vfit/body/size_chart.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace vfit::body {

/// One body of the dataset.
struct BodyRecord {
  std::string id;     ///< e.g. "body_007"; the mesh is `<id>.obj`
  BodyParams params;
  Measurements measurements;
  SizeClass size = SizeClass::M;
  std::string split;  ///< "train" or "test"
  std::map<std::string, Eigen::Vector3d> joints;  ///< m, as built
};

/// Uniform sampling ranges of the sliders (the rest stay at their defaults; fully Asian).
struct SliderRanges {
  double height[2] = {0.42, 0.68};
  double weight[2] = {0.05, 0.95};
  double muscle[2] = {0.3, 0.7};
  double breast_size[2] = {0.15, 0.85};
  double breast_firmness[2] = {0.3, 0.7};
  double proportions[2] = {0.3, 0.8};
  double age[2] = {0.5, 0.62};       ///< 25–40 years
  double girth_sliders = 0.3;        ///< bust/waist/hips measurement sliders in ±this
  double height_band[2] = {1.45, 1.72};  ///< m, accepted body heights
  double hips_margin = 0.04;  ///< m, accepted hips: the class's chart range widened by this
};

struct BodyDatasetOptions {
  std::uint64_t seed = 2026;
  int per_class = 27;       ///< bodies per class
  int test_per_class = 3;   ///< of which test bodies
  int max_candidates = 20000;
  SliderRanges ranges;
};

struct BodyDataset {
  BodyDatasetOptions options;
  std::vector<BodyRecord> bodies;  ///< class S first, then M, then L
  int candidates_drawn = 0;
};

/// Samples the dataset. `progress(accepted, total)` is called as bodies are accepted.
/// Throws Error if the ranges cannot fill every class within `max_candidates` draws.
BodyDataset generate_body_dataset(const BodyDatasetOptions& options = {}, const BodyModel& model = BodyModel::shipped(),
                                  const std::function<void(int, int)>& progress = {});

/// Writes `<dir>/<id>.obj` (with a sidecar `<id>.obj.json`: sliders, measurements, joints,
/// seed) for every body, then `<dir>/manifest.json`. Every write is atomic.
void write_body_dataset(const BodyDataset& dataset, const std::filesystem::path& dir,
                        const BodyModel& model = BodyModel::shipped(),
                        const std::function<void(int, int)>& progress = {});

nlohmann::json to_json(const BodyRecord& r);
/// The largest per-class count a manifest may hold (bodies are listed three classes deep).
inline constexpr int kMaxBodiesPerClass = 100000;
/// One body of a manifest, every field checked (json_fields.hpp): a safe id (it names files),
/// the size class, the split, the sliders in range, measurements in cm, joints in m.
BodyRecord body_record_from_json(const JsonFields& j);
BodyRecord body_record_from_json(const nlohmann::json& j);
/// Reads `<dir>/manifest.json`; throws InputError naming the file for a malformed manifest.
BodyDataset read_body_manifest(const std::filesystem::path& dir);
/// Loads one body of a dataset folder: its mesh (checked against the vfit topology) and joints.
Body load_dataset_body(const std::filesystem::path& dir, const BodyRecord& record,
                       const BodyModel& model = BodyModel::shipped());

}  // namespace vfit::body
