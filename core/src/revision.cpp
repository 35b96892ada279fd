// The version string, with the git revision generated at build time (cmake/VfitRevision.cmake).
#include "vfit/core/paths.hpp"

#include "vfit_revision.h"

namespace vfit {

std::string version_string() { return std::string(VFIT_VERSION) + " (git " + VFIT_GIT_REVISION + ")"; }

}  // namespace vfit
