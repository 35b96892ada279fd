#pragma once
/// \file fit_report.hpp
/// The fit report of one garment in every size on one body: measures (garment_fit.hpp), labels
/// and the recommended size (fit_labels.hpp), and what the size chart alone would say; as JSON
/// (fit.json) and Markdown (fit.md).
#include "vfit/fit/fit_labels.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace vfit::fit {

struct SizeFit {
  std::string size;
  GarmentFit fit;
  SizeLabels labels;
  double stretch_limit_pct = 0;
  double predict_s = 0, refine_s = 0, measure_s = 0;  ///< wall time of each stage for this size
};

struct FitReport {
  std::string garment;
  body::Measurements body;      ///< the body's tape measurements
  std::vector<SizeFit> sizes;   ///< ascending
  Recommendation recommended;
  std::string chart_size;       ///< the size chart's pick (chart_size()), empty without a chart
  std::string chart_basis;      ///< e.g. "bust 88.0 cm"
};

/// Labels every size (`sizes[i].fit` and `stretch_limit_pct` must be set) and recommends one.
Recommendation label_sizes(std::vector<SizeFit>& sizes, const FitThresholds& thresholds);

/// A per-vertex map of a size's fit for pictures: "stretch" (%, up to the fabric's stretch
/// limit), "pressure" (kPa, up to the 2.3 kPa comfort level) or "ease" (mm, up to 50).
struct FitMap {
  const char* name;
  const char* unit;
  double vmax;                    ///< top of the colour scale
  const Eigen::VectorXd* values;  ///< per garment vertex (points into the SizeFit)
};
/// Throws InputError for another map name.
FitMap fit_map(const SizeFit& size, const std::string& map);

/// The size chart's pick: the size whose chart body girth (the pattern's size_chart_cm:
/// "body_bust", else "body_hips") is nearest to the body's. `charts` parallel to `sizes`.
std::string chart_size(const std::vector<std::string>& sizes, const std::vector<nlohmann::json>& charts,
                       const body::Measurements& m, std::string* basis = nullptr);

nlohmann::json to_json(const FitReport& r);
std::string to_markdown(const FitReport& r);

}  // namespace vfit::fit
