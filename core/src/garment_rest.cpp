#include "vfit/core/garment_rest.hpp"

#include "vfit/core/error.hpp"

#include <cmath>

namespace vfit {

void GarmentRest::validate(int faces, int vertices, const std::string& what) const {
  auto fail = [&](const std::string& m) { throw InputError(what + ": inconsistent garment rest shape (" + m + ")"); };
  if (rest.rows() != faces) fail(std::to_string(rest.rows()) + " rest triangles for " + std::to_string(faces) + " faces");
  if (feature.size() != vertices)
    fail(std::to_string(feature.size()) + " vertex features for " + std::to_string(vertices) + " vertices");
  if (!rest.allFinite()) fail("non-finite rest edges");
  for (Eigen::Index f = 0; f < rest.rows(); ++f)
    if (rest(f, 0) * rest(f, 3) - rest(f, 1) * rest(f, 2) <= 0) fail("rest triangle " + std::to_string(f) + " is degenerate or flipped");
  if (feature.size() && (feature.minCoeff() < 0 || feature.maxCoeff() > 4)) fail("unknown vertex feature");
  for (double k : {stretch_warp, stretch_weft, shear})
    if (!(k > 0) || !std::isfinite(k)) fail("fabric stiffness must be positive");
  if (!(stretch_limit > 0) || !std::isfinite(stretch_limit)) fail("stretch limit must be positive");
}

}  // namespace vfit
