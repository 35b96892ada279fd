#include "vfit/core/paths.hpp"

#include <cstdlib>

namespace vfit {

std::filesystem::path data_dir() {
  if (const char* env = std::getenv("VFIT_DATA_DIR"); env && *env) return env;
  return VFIT_DEFAULT_DATA_DIR;
}

std::filesystem::path pattern_dir() {
  if (const char* env = std::getenv("VFIT_PATTERN_DIR"); env && *env) return env;
  return VFIT_DEFAULT_PATTERN_DIR;
}

std::string version_string() { return std::string(VFIT_VERSION) + " (git " + VFIT_GIT_REVISION + ")"; }

}  // namespace vfit
