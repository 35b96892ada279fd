#pragma once
/// \file size_chart.hpp
/// The women's size chart that defines the body classes S / M / L of the dataset.
///
/// Source: JIS L 4005:2001 "Sizing systems for women's garments", range sizes S, M, L for adult
/// women (bust 72–80, 79–87, 86–94 cm; hips 82–90, 87–95, 92–100 cm; height 148–156, 154–162,
/// 154–162 cm). The original study used Asian female bodies, so a Japanese chart fits it. The
/// standard's ranges overlap by 1 cm; vfit classifies by bust girth with the boundaries at the
/// middle of each overlap: S [72, 79.5), M [79.5, 86.5), L [86.5, 94] cm.
#include "vfit/body/measurements.hpp"

#include <array>
#include <optional>
#include <string>

namespace vfit::body {

enum class SizeClass { S = 0, M = 1, L = 2 };

struct SizeChartRow {
  SizeClass size;
  const char* name;
  double bust_lo, bust_hi;      ///< m, [lo, hi) classification interval
  double hips_lo, hips_hi;      ///< m, the chart's nominal range (informative)
  double height_lo, height_hi;  ///< m, the chart's nominal range (informative)
};

inline constexpr std::array<SizeChartRow, 3> kSizeChart = {{
    {SizeClass::S, "S", 0.720, 0.795, 0.82, 0.90, 1.48, 1.56},
    {SizeClass::M, "M", 0.795, 0.865, 0.87, 0.95, 1.54, 1.62},
    {SizeClass::L, "L", 0.865, 0.940, 0.92, 1.00, 1.54, 1.62},
}};

/// The class of a body by its bust girth, or nullopt outside the chart.
std::optional<SizeClass> classify(const Measurements& m);
const char* to_string(SizeClass s);
SizeClass size_class_from_string(const std::string& s);

}  // namespace vfit::body
