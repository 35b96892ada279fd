#pragma once
/// \file body_point_search.hpp
/// The body points of a cloth on a MeshCollider (core/points_under_cloth.hpp: body vertices
/// whose normal line meets a cloth face less than the contact band above them), for the
/// simulator's steps and the static equilibrium alike: picks the candidate faces from the cloth
/// vertices' distance bounds and keeps, per cloth vertex, a body vertex near it (found by an AABB
/// query once, then walked down the body's vertex graph each call) as the faces' seeds.
#include "vfit/core/points_under_cloth.hpp"
#include "vfit/sim/collider.hpp"

#include <vector>

namespace vfit::sim {

class BodyPointSearch {
public:
  /// The search settings of the simulator: 5 mm behind the faces, the flood over the face grown
  /// by half, seeds walked to the face; `band` (m) is the clearance searched.
  static PointsUnderClothOptions options(double band);
  /// Body points of cloth `x` (faces F) on `body`. `bound[i]` is a lower bound of cloth vertex
  /// i's distance to the body (m; +inf: never a candidate, e.g. pinned): a face is searched only
  /// if a corner's bound is below its longest edge plus the clearance and depth searched.
  std::vector<PointUnderCloth> find(const RowMatrixX3d& x, const RowMatrixX3i& F, const std::vector<double>& bound,
                                    const MeshCollider& body, const PointsUnderClothOptions& options);

private:
  std::vector<int> m_hint;              ///< per cloth vertex, a body vertex near it (−1: none yet)
  Eigen::Index m_body_vertices = -1;    ///< the body's vertex count the hints index
};

}  // namespace vfit::sim
