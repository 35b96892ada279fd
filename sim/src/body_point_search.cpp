#include "vfit/sim/body_point_search.hpp"

#include <algorithm>
#include <limits>

namespace vfit::sim {

PointsUnderClothOptions BodyPointSearch::options(double band) {
  PointsUnderClothOptions o;
  o.clearance = band;
  o.depth = 0.005;
  o.grow = 0.5;
  o.walk_seeds = true;
  return o;
}

std::vector<PointUnderCloth> BodyPointSearch::find(const RowMatrixX3d& x, const RowMatrixX3i& F,
                                                   const std::vector<double>& bound, const MeshCollider& body,
                                                   const PointsUnderClothOptions& o) {
  const auto n = static_cast<size_t>(x.rows());
  const RowMatrixX3d& B = body.mesh().V;
  if (m_hint.size() != n || m_body_vertices != B.rows()) {
    m_hint.assign(n, -1);
    m_body_vertices = B.rows();
  }
  std::vector<int> faces, seeds;
  std::vector<char> walked(n, 0);
  for (int f = 0; f < F.rows(); ++f) {
    double longest = 0, nearest = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      longest = std::max(longest, (x.row(a) - x.row(b)).norm());
      nearest = std::min(nearest, bound[static_cast<size_t>(a)]);
    }
    // Every point of the face is within its longest edge of each corner.
    if (!(nearest < longest + o.clearance + o.depth)) continue;
    faces.push_back(f);
    for (int k = 0; k < 3; ++k) {
      const auto v = static_cast<size_t>(F(f, k));
      const Eigen::Vector3d p = x.row(F(f, k)).transpose();
      if (m_hint[v] < 0)
        m_hint[v] = body.nearest_vertex(p);
      else if (!walked[v])
        m_hint[v] = body.walk_to_nearest_vertex(p, m_hint[v]);
      walked[v] = 1;
      seeds.push_back(m_hint[v]);
    }
  }
  return points_under_cloth(x, F, faces, B, body.vertex_normals(), body.vertex_neighbours(), seeds, 3, o);
}

}  // namespace vfit::sim
