#include "vfit/body/size_chart.hpp"

#include "vfit/core/error.hpp"

namespace vfit::body {

std::optional<SizeClass> classify(const Measurements& m) {
  for (const auto& row : kSizeChart)
    if (m.bust >= row.bust_lo && m.bust < row.bust_hi) return row.size;
  if (m.bust == kSizeChart.back().bust_hi) return SizeClass::L;
  return std::nullopt;
}

const char* to_string(SizeClass s) { return kSizeChart[static_cast<int>(s)].name; }

SizeClass size_class_from_string(const std::string& s) {
  for (const auto& row : kSizeChart)
    if (s == row.name) return row.size;
  throw InputError("unknown body size class '" + s + "' (use S, M or L)");
}

}  // namespace vfit::body
