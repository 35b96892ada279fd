#pragma once
/// \file fit_sizes.hpp
/// The fit report of a garment in every size on one body, from the rules: predict each size,
/// remove its interpenetration (refine), measure its fit (fit/garment_fit.hpp: ease on the
/// refined garment, strain and pressure on the prediction, see FitMeasurer::measure), label the
/// regions and recommend a size.
#include "vfit/body/body_model.hpp"
#include "vfit/fit/fit_report.hpp"
#include "vfit/learn/rule.hpp"
#include "vfit/refine/refiner.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace vfit::pipeline {

/// One garment's rules, one per size of its pattern, in the pattern's size order.
struct SizeRules {
  std::string garment;
  std::filesystem::path pattern;
  std::vector<std::string> sizes;
  std::vector<learn::Rule> rules;
};

/// Loads DIR/<garment>-<size>.rule for every size of the pattern (default
/// pattern_dir()/<garment>.json). Throws InputError naming the file for a missing size, a rule
/// of another garment or size, a rule without a rest shape (trained by an older vfit), or a rule
/// trained on another version of the pattern (its recorded hash differs from the file's).
SizeRules load_size_rules(const std::filesystem::path& dir, const std::string& garment,
                          const std::filesystem::path& pattern = {});

struct FitSizesOptions {
  bool refine = true;
  refine::RefineOptions refine_options;
  fit::FitOptions fit;
  /// m: a rule at the pattern's own resolution (over four times the vertices of the pattern
  /// meshed at this edge) is refined two-level on that meshing (refiner.hpp; upsample.hpp's
  /// two_level_space, as Table 1 does); 0: always directly. Measured on the full reproduction's
  /// T-shirt rules (25k–35k vertices), 9 test bodies: the refinement of a four-size report
  /// 2.6 s directly, 0.81–1.02 s two-level, under the same load (1.15 s directly on a quiet machine).
  double coarse_space_edge = 0.05;
};

/// Fit reports of one garment's sizes on any number of bodies: holds the rules, one refiner per
/// size and the measurer (what a server keeps between requests); each report is for a new body.
/// The constructor refines every size once on the model's default body, so that the refiners'
/// nearest-point hints are seeded before the first report.
class SizeFitter {
public:
  SizeFitter(SizeRules rules, fit::FitThresholds thresholds, FitSizesOptions options = {});
  /// The report for `body` (a vfit body with joints); `measurements` when already known (a body
  /// fitted to measurements), else it is measured. `garments` (optional) receives each size's
  /// final garment mesh. With `only_size` (a size of the rules), only that size is fitted and
  /// recommended (a page showing one size while a slider moves).
  fit::FitReport report(const body::Body& body, const body::Measurements* measurements = nullptr,
                        std::vector<TriMesh>* garments = nullptr, const std::string& only_size = {});
  const SizeRules& rules() const { return m_rules; }

private:
  SizeRules m_rules;
  fit::FitThresholds m_thresholds;
  FitSizesOptions m_opt;
  std::vector<refine::Refiner> m_refiners;
  fit::FitMeasurer m_measurer;  ///< its body's surface is shared by the refiners
  std::vector<fit::MeasureHints> m_hints;  ///< per size, kept from the previous body
};

}  // namespace vfit::pipeline
