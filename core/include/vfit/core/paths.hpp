#pragma once
/// \file paths.hpp
/// Where vfit finds its shipped inputs (body assets, fabric presets, fit thresholds, patterns).
///
/// data_dir(), in this order: the folder given to set_data_dir(); $VFIT_DATA_DIR; `share/vfit/data`
/// beside the running program's prefix (`<exe>/../share/vfit/data`: an installed vfit finds its
/// installed data); the source tree's `data/` (a build tree); the configured install prefix's
/// `share/vfit/data`. pattern_dir() the same with `patterns`, $VFIT_PATTERN_DIR and
/// set_pattern_dir(). A program linking an installed vfit can pass `${vfit_DATA_DIR}` and
/// `${vfit_PATTERN_DIR}` (set by find_package(vfit), relative to the installed prefix) to the setters.
#include <filesystem>
#include <string>

namespace vfit {

std::filesystem::path data_dir();
std::filesystem::path pattern_dir();
/// Overrides where data_dir() / pattern_dir() look (an empty path restores the search).
void set_data_dir(const std::filesystem::path& dir);
void set_pattern_dir(const std::filesystem::path& dir);
/// The vfit version string, e.g. "0.1.0 (git abc1234)".
std::string version_string();

}  // namespace vfit
