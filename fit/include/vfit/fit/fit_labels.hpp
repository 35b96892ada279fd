#pragma once
/// \file fit_labels.hpp
/// Labels per region (too tight / snug / good / loose / too loose) from documented thresholds
/// (data/fit/thresholds.json, with their sources), and a recommended size.
///
/// Recommendation: the smallest size in which no region is too tight or snug (the size a shopper
/// can wear without pull lines); when every size has one, the size with the fewest such regions,
/// the larger on a tie. The reason names the deciding region of the next smaller size.
#include "vfit/fit/garment_fit.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace vfit::fit {

enum class Label : int { TooTight = 0, Snug = 1, Good = 2, Loose = 3, TooLoose = 4 };
/// "too tight", "snug", "good", "loose", "too loose".
const char* to_string(Label l);

struct EaseBand {
  double snug_below = 5, loose_above = 30, too_loose_above = 60;  ///< mm
};

struct FitThresholds {
  double stretch_snug_pct = 1.0;
  double pressure_snug_kpa = 2.3, pressure_too_tight_kpa = 4.7;
  /// The pressure labels apply where at least this share of the region's vertices touch the skin
  /// (below it the region rests on a few points: a mean over one or two vertices of a 5 cm mesh
  /// is not a band of pressure).
  double pressure_min_contact_share = 0.1;
  /// The girth-stretch labels apply only where the region touches the skin (at least one vertex
  /// in contact): a region hanging free is not made tight by the body.
  bool stretch_needs_contact = true;
  std::array<EaseBand, kFitRegions> ease;
};

/// Loads data_dir()/fit/thresholds.json (or `file`). Throws InputError naming the file.
FitThresholds load_thresholds(const std::filesystem::path& file = {});

/// A region's label and the measure that decided it ("stretch p95 6.1 % ≥ 5 %").
struct RegionLabel {
  Label label = Label::Good;
  std::string why;
};
RegionLabel label_region(FitRegion region, const RegionFit& fit, double stretch_limit_pct, const FitThresholds& t);

struct SizeLabels {
  std::string size;
  std::array<std::optional<RegionLabel>, kFitRegions> regions;
  int tight_regions() const;  ///< regions labelled too tight or snug
};

struct Recommendation {
  int index = -1;       ///< into the sizes given
  std::string size, reason;
};
/// `sizes` in ascending order (S, M, L, XL).
Recommendation recommend(const std::vector<SizeLabels>& sizes);

}  // namespace vfit::fit
