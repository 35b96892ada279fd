#include "vfit/sim/cloth_model.hpp"

#include "vfit/sim/energies.hpp"

#include <Eigen/Geometry>

#include <map>

namespace vfit::sim {

ClothModel make_cloth_model(const RowMatrixX3d& rest, const RowMatrixX3i& F, const Fabric& fab,
                            const std::vector<std::pair<int, int>>& stitches, double stitch_k) {
  ClothModel m;
  m.num_vertices = static_cast<int>(rest.rows());
  m.faces = F;
  m.mass = Eigen::VectorXd::Zero(m.num_vertices);
  const Eigen::VectorXd area = face_areas(rest, F);
  // Edge → (area share, opposite vertices).
  struct EdgeInfo {
    double area = 0;
    std::vector<int> opposite;
  };
  std::map<std::pair<int, int>, EdgeInfo> edges;
  for (int f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      m.mass(F(f, k)) += fab.density * area(f) / 3.0;
      const int a = F(f, k), b = F(f, (k + 1) % 3), c = F(f, (k + 2) % 3);
      auto& e = edges[{std::min(a, b), std::max(a, b)}];
      e.area += area(f);
      e.opposite.push_back(c);
    }
  }
  for (const auto& [key, info] : edges) {
    const auto [i, j] = key;
    const Eigen::Vector3d d = rest.row(i) - rest.row(j);
    const double L = d.norm();
    if (L <= 0) continue;
    const double c = d.y() / L, s = d.x() / L;  // grain along material +y
    const double Y = fab.stretch_warp * c * c * c * c + fab.stretch_weft * s * s * s * s + 4 * fab.shear * s * s * c * c;
    const double k = Y * info.area / (L * L);
    m.springs.push_back({i, j, L, k, fab.stiffening * k, fab.stretch_limit, fab.compression});
    if (info.opposite.size() == 2) {
      Bend b{{i, j, info.opposite[0], info.opposite[1]}, Eigen::Vector4d::Zero()};
      b.K = bending_weights(rest.row(i), rest.row(j), rest.row(b.v[2]), rest.row(b.v[3]), fab.bending);
      m.bends.push_back(b);
    }
  }
  for (auto [a, b] : stitches) m.stitches.push_back({a, b, 0.0, stitch_k});
  return m;
}

}  // namespace vfit::sim
