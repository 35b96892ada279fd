#pragma once
/// \file table1.hpp
/// Table 1 of the original study as a value: for each (rule, drape dataset) pair, the rule's
/// evaluation on the dataset's test bodies (evaluate.hpp), its training report, for the main
/// rules (the first two) the timings of the rule carried to the pattern's own resolution, and the
/// original's figures for that garment size where the original has them. Formatting (Markdown,
/// JSON, renders) is the caller's (`vfit table1`).
///
/// The domain decisions live here: rules finer than the coarse space (5 cm) are refined by the
/// two-level refinement over the pattern's 5 cm meshing (refiner.hpp); a main rule learned at a
/// coarser mesh is also carried (barycentric upsampling, upsample.hpp) to the pattern's own mesh
/// and timed there (cold, a new body each call).
#include "vfit/learn/rule.hpp"
#include "vfit/pipeline/drape_dataset.hpp"
#include "vfit/pipeline/evaluate.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace vfit::pipeline {

/// A row of the original's Table 1 (data/table1/original.json).
struct OriginalFigures {
  std::string garment, size;
  int vertices = 0;                                  ///< approximate, as the original states it
  double predict_time_s = 0, refine_time_s = 0;      ///< s
  double position_error_mm = 0, shape_error_mm = 0;  ///< mm
};

/// The original's figures for `garment` `size`, if its Table 1 has that row. Reads
/// data_dir()/table1/original.json (or `file`), every field checked (json_fields.hpp).
std::optional<OriginalFigures> original_figures(const std::string& garment, const std::string& size,
                                                const std::filesystem::path& file = {});

struct Table1Options {
  EvaluateOptions evaluate;   ///< timing repeats and refinement options
  int full_res_repeats = 5;   ///< rounds through the test bodies for the full-resolution timings
  bool full_res = true;       ///< time the main rules carried to the pattern's own resolution
  /// m: the two-level refinement's coarse space is the pattern meshed at this edge length, for
  /// rules finer than it (and the carried full-resolution rules).
  double coarse_space_edge = 0.05;
  int main_rules = 2;         ///< the first this many rules are the table's columns
};

struct Table1Entry {
  std::string label;                        ///< e.g. "T-shirt XL"
  learn::Rule rule;
  DrapeDataset data;
  Evaluation eval;
  nlohmann::json train;                     ///< the rule's sidecar (training report), null if absent
  std::optional<TimingEvaluation> full;     ///< the rule carried to the pattern's own resolution
  std::optional<OriginalFigures> original;  ///< the original's figures for this garment size
};

struct Table1 {
  std::vector<Table1Entry> entries;  ///< in the order given; the first main_rules are the columns
  Table1Options options;
};

/// "T-shirt XL", "dress M", else "GARMENT SIZE".
std::string garment_label(const std::string& garment, const std::string& size);

/// Evaluates each (rule file, drape dataset folder) pair. `progress(label)` after each.
/// Throws InputError for a rule or dataset that cannot be read or do not match.
Table1 table1(const std::vector<std::pair<std::filesystem::path, std::filesystem::path>>& rules_and_drapes,
              const Table1Options& options = {}, const std::function<void(const std::string&)>& progress = {});

}  // namespace vfit::pipeline
