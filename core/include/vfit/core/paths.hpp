#pragma once
/// \file paths.hpp
/// Where vfit finds its shipped inputs (body assets, fabric presets, patterns).
#include <filesystem>
#include <string>

namespace vfit {

/// The shipped data folder: $VFIT_DATA_DIR if set, else the source tree's `data/`.
std::filesystem::path data_dir();
/// The pattern folder: $VFIT_PATTERN_DIR if set, else the source tree's `patterns/`.
std::filesystem::path pattern_dir();
/// The vfit version string, e.g. "0.1.0 (git abc1234)".
std::string version_string();

}  // namespace vfit
