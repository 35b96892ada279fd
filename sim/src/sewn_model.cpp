#include "vfit/sim/sewn_model.hpp"

#include "vfit/sim/energies.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace vfit::sim {

namespace {
/// The vertex of triangle (a, b, c) at distances da from a and db from b, in the plane z = 0 with
/// a = (0, 0) and b = (L, 0), on the side `sign` of the x axis.
Eigen::Vector3d apex(double L, double da, double db, double sign) {
  const double u = (da * da - db * db + L * L) / (2 * L);
  return {u, sign * std::sqrt(std::max(0.0, da * da - u * u)), 0.0};
}
}  // namespace

SewnModel sew_model(const ClothModel& in, const RowMatrixX3d& rest, const Fabric& fabric) {
  const int n = in.num_vertices;
  std::vector<std::pair<int, int>> pairs;
  for (const auto& s : in.stitches) pairs.emplace_back(s.i, s.j);
  SewnModel out;
  out.welding = make_welding(n, pairs);
  const std::vector<int>& merged_of = out.welding.of;
  const int count = out.welding.count;
  ClothModel& m = out.model;
  m.num_vertices = count;
  m.mass = Eigen::VectorXd::Zero(count);
  for (int i = 0; i < n; ++i) m.mass(merged_of[i]) += in.mass(i);
  for (Spring s : in.springs) {
    s.i = merged_of[s.i];
    s.j = merged_of[s.j];
    if (s.i != s.j) m.springs.push_back(s);
  }
  for (Bend b : in.bends) {
    for (int& v : b.v) v = merged_of[v];
    bool distinct = true;
    for (int a = 0; a < 4; ++a)
      for (int c = a + 1; c < 4; ++c) distinct = distinct && b.v[a] != b.v[c];
    if (distinct) m.bends.push_back(b);
  }
  m.faces = in.faces;
  for (Eigen::Index f = 0; f < m.faces.rows(); ++f)
    for (int k = 0; k < 3; ++k) m.faces(f, k) = merged_of[in.faces(f, k)];
  // Bending across the seams: a merged edge with one triangle from each side of a seam (its two
  // garment edges differ) gets a stencil whose rest state is the two triangles unfolded flat.
  struct Side {
    int face, a, b, c;  // garment vertices: the edge (a, b) and the opposite c
  };
  std::map<std::pair<int, int>, std::vector<Side>> edge_faces;
  for (Eigen::Index f = 0; f < in.faces.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = in.faces(f, k), b = in.faces(f, (k + 1) % 3), c = in.faces(f, (k + 2) % 3);
      const int ma = merged_of[a], mb = merged_of[b];
      edge_faces[{std::min(ma, mb), std::max(ma, mb)}].push_back({static_cast<int>(f), ma < mb ? a : b, ma < mb ? b : a, c});
    }
  for (const auto& [edge, sides] : edge_faces) {
    if (sides.size() != 2 || edge.first == edge.second) continue;
    const Side &s0 = sides[0], &s1 = sides[1];
    if (s0.a == s1.a && s0.b == s1.b) continue;  // an edge inside a panel: it has its stencil already
    auto dist = [&](int i, int j) { return (rest.row(i) - rest.row(j)).norm(); };
    const double L = 0.5 * (dist(s0.a, s0.b) + dist(s1.a, s1.b));
    if (L <= 0) continue;
    const Eigen::Vector3d x0 = Eigen::Vector3d::Zero(), x1(L, 0, 0);
    const Eigen::Vector3d x2 = apex(L, dist(s0.a, s0.c), dist(s0.b, s0.c), 1.0);
    const Eigen::Vector3d x3 = apex(L, dist(s1.a, s1.c), dist(s1.b, s1.c), -1.0);
    Bend b{{edge.first, edge.second, merged_of[s0.c], merged_of[s1.c]}, Eigen::Vector4d::Zero()};
    if (b.v[2] == b.v[3]) continue;
    b.K = bending_weights(x0, x1, x2, x3, fabric.bending);
    m.bends.push_back(b);
  }
  // The seams' stencils cover the triangles beside them, which the panels' shares left short.
  cover_faces_with_bending(m, face_areas(rest, in.faces));
  return out;
}

}  // namespace vfit::sim
