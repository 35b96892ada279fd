#include "vfit/sim/cloth_model.hpp"

#include "vfit/core/error.hpp"
#include "vfit/sim/energies.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

namespace vfit::sim {

RowMatrixX3d grain_field(const RowMatrixX3d& rest, const RowMatrixX3i& F, const Eigen::Vector3d& grain) {
  RowMatrixX3d G(F.rows(), 3);
  for (int f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = rest.row(F(f, 0)), b = rest.row(F(f, 1)), c = rest.row(F(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    const Eigen::Vector3d t = grain - grain.dot(n) * n;
    if (!(t.norm() > 1e-3 * grain.norm()))
      throw Error("grain direction (" + std::to_string(grain.x()) + ", " + std::to_string(grain.y()) + ", " +
                  std::to_string(grain.z()) + ") is normal to cloth face " + std::to_string(f));
    G.row(f) = t.normalized().transpose();
  }
  return G;
}

ClothModel make_cloth_model(const RowMatrixX3d& rest, const RowMatrixX3i& F, const RowMatrixX3d& face_grain,
                            const Fabric& fab, const std::vector<std::pair<int, int>>& stitches, double stitch_k) {
  if (face_grain.rows() != F.rows()) throw Error("cloth model: one grain direction per face expected");
  ClothModel m;
  m.num_vertices = static_cast<int>(rest.rows());
  m.faces = F;
  m.mass = Eigen::VectorXd::Zero(m.num_vertices);
  const Eigen::VectorXd area = face_areas(rest, F);
  // Edge → (area share, opposite vertices).
  struct EdgeInfo {
    double area = 0;
    std::vector<int> opposite;
    Eigen::Vector3d grain = Eigen::Vector3d::Zero();  // sum of the faces' warp directions, signs aligned
  };
  std::map<std::pair<int, int>, EdgeInfo> edges;
  for (int f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      m.mass(F(f, k)) += fab.density * area(f) / 3.0;
      const int a = F(f, k), b = F(f, (k + 1) % 3), c = F(f, (k + 2) % 3);
      auto& e = edges[{std::min(a, b), std::max(a, b)}];
      e.area += area(f);
      e.opposite.push_back(c);
      const Eigen::Vector3d g = face_grain.row(f).transpose();
      e.grain += e.grain.dot(g) < 0 ? Eigen::Vector3d(-g) : g;
    }
  }
  for (const auto& [key, info] : edges) {
    const auto [i, j] = key;
    const Eigen::Vector3d d = rest.row(i) - rest.row(j);
    const double L = d.norm();
    if (L <= 0) continue;
    // cos θ, sin θ of the angle between the edge and the warp, in the cloth's own plane.
    const Eigen::Vector3d g = info.grain.normalized();
    const double c = std::clamp(std::abs(d.dot(g)) / L, 0.0, 1.0), s2 = 1.0 - c * c;
    const double Y = fab.stretch_warp * c * c * c * c + fab.stretch_weft * s2 * s2 + 4 * fab.shear * s2 * c * c;
    const double k = Y * info.area / (L * L);
    m.springs.push_back({i, j, L, k, fab.stiffening * k, fab.stretch_limit, fab.compression, fab.jamming});
    if (info.opposite.size() == 2) {
      Bend b{{i, j, info.opposite[0], info.opposite[1]}, Eigen::Vector4d::Zero()};
      b.K = bending_weights(rest.row(i), rest.row(j), rest.row(b.v[2]), rest.row(b.v[3]), fab.bending);
      m.bends.push_back(b);
    }
  }
  for (auto [a, b] : stitches) m.stitches.push_back({a, b, 0.0, stitch_k});
  cover_faces_with_bending(m, area);
  return m;
}

void cover_faces_with_bending(ClothModel& m, const Eigen::VectorXd& face_rest_area) {
  if (face_rest_area.size() != m.faces.rows()) throw Error("cover_faces_with_bending: one rest area per face expected");
  auto key = [](int a, int b, int c) {
    std::array<int, 3> t{a, b, c};
    std::sort(t.begin(), t.end());
    return t;
  };
  std::map<std::array<int, 3>, int> face_of;
  for (int f = 0; f < m.faces.rows(); ++f) face_of.emplace(key(m.faces(f, 0), m.faces(f, 1), m.faces(f, 2)), f);
  std::vector<std::array<int, 2>> faces_of_bend(m.bends.size());
  std::vector<int> stencils(m.faces.rows(), 0);
  for (size_t e = 0; e < m.bends.size(); ++e) {
    const auto& v = m.bends[e].v;
    for (int side = 0; side < 2; ++side) {
      const auto it = face_of.find(key(v[0], v[1], v[2 + side]));
      if (it == face_of.end())
        throw Error("cover_faces_with_bending: bending stencil " + std::to_string(e) + " has no face (" + std::to_string(v[0]) +
                    ", " + std::to_string(v[1]) + ", " + std::to_string(v[2 + side]) + ")");
      faces_of_bend[e][side] = it->second;
      ++stencils[it->second];
    }
  }
  for (size_t e = 0; e < m.bends.size(); ++e) {
    const int f0 = faces_of_bend[e][0], f1 = faces_of_bend[e][1];
    const double A0 = face_rest_area[f0], A1 = face_rest_area[f1];
    if (!(A0 + A1 > 0)) continue;
    const double share = 3.0 * (A0 / stencils[f0] + A1 / stencils[f1]) / (A0 + A1);
    Bend& b = m.bends[e];
    b.K *= std::sqrt(share / b.area_share);
    b.area_share = share;
  }
}

std::vector<std::pair<int, int>> interaction_pairs(const ClothModel& m, bool bending_wings) {
  std::vector<std::pair<int, int>> pairs;
  for (const auto& s : m.springs) pairs.emplace_back(s.i, s.j);
  for (const auto& s : m.stitches) pairs.emplace_back(s.i, s.j);
  for (const auto& b : m.bends)
    for (int a = 0; a < 4; ++a)
      for (int c = a + 1; c < 4; ++c)
        if (bending_wings || a < 2) pairs.emplace_back(b.v[a], b.v[c]);
  return pairs;
}

}  // namespace vfit::sim
