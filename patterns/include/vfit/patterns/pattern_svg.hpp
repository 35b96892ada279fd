#pragma once
/// \file pattern_svg.hpp
/// Drawing a pattern file as a pattern maker would: every panel with its edge names, the two
/// edges of each seam in the same colour, grain lines, and all sizes overlaid as a grading nest
/// (the highlighted size drawn bold).
#include <filesystem>
#include <string>

namespace vfit::patterns {

/// SVG text of every size of `file`; `highlight` (default: the file's default size) is bold.
std::string pattern_svg(const std::filesystem::path& file, const std::string& highlight = {});

}  // namespace vfit::patterns
