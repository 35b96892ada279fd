#include "vfit/sim/drape_coefficient.hpp"

#include "vfit/core/error.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <vector>

namespace vfit::sim {

double shadow_area(const TriMesh& m, double res, double half) {
  if (!(res > 0) || !(half > res)) throw Error("shadow_area: the grid needs a positive resolution below its extent");
  const int n = static_cast<int>(std::ceil(2 * half / res));
  std::vector<char> grid(static_cast<size_t>(n) * n, 0);
  for (int f = 0; f < m.num_faces(); ++f) {
    Eigen::Vector2d p[3];
    for (int k = 0; k < 3; ++k) p[k] = {m.V(m.F(f, k), 0), m.V(m.F(f, k), 2)};
    // Barycentric coordinates of the cell centres in the projected triangle.
    const double den = (p[1] - p[2]).y() * (p[0] - p[2]).x() + (p[2] - p[1]).x() * (p[0] - p[2]).y();
    if (std::abs(den) < 1e-16) continue;  // seen edge-on: no area
    const Eigen::Vector2d lo = p[0].cwiseMin(p[1]).cwiseMin(p[2]), hi = p[0].cwiseMax(p[1]).cwiseMax(p[2]);
    for (int ix = std::max(0, int((lo.x() + half) / res)); ix <= std::min(n - 1, int((hi.x() + half) / res)); ++ix)
      for (int iz = std::max(0, int((lo.y() + half) / res)); iz <= std::min(n - 1, int((hi.y() + half) / res)); ++iz) {
        const Eigen::Vector2d q((ix + 0.5) * res - half, (iz + 0.5) * res - half);
        const double a = ((p[1] - p[2]).y() * (q - p[2]).x() + (p[2] - p[1]).x() * (q - p[2]).y()) / den;
        const double b = ((p[2] - p[0]).y() * (q - p[2]).x() + (p[0] - p[2]).x() * (q - p[2]).y()) / den;
        if (a >= 0 && b >= 0 && a + b <= 1) grid[static_cast<size_t>(ix) * n + iz] = 1;
      }
  }
  double count = 0;
  for (char c : grid) count += c;
  return count * res * res;
}

double drape_coefficient(const TriMesh& mesh, double support_radius, double specimen_radius) {
  if (!(support_radius > 0) || !(specimen_radius > support_radius))
    throw Error("drape_coefficient: the specimen must be larger than its support");
  const double a_support = M_PI * support_radius * support_radius, a_specimen = M_PI * specimen_radius * specimen_radius;
  return (shadow_area(mesh, 0.001, specimen_radius + 0.05) - a_support) / (a_specimen - a_support);
}

int drape_nodes(const TriMesh& m, double prominence) {
  constexpr int kSectors = 360;
  std::vector<double> outer(kSectors, 0.0);
  auto add = [&](const Eigen::Vector3d& x) {
    const double r = std::hypot(x.x(), x.z());
    double a = std::atan2(x.z(), x.x()) * 180 / M_PI;
    if (a < 0) a += 360;
    const int s = std::min(kSectors - 1, static_cast<int>(a));
    outer[s] = std::max(outer[s], r);
  };
  for (int f = 0; f < m.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d a = m.V.row(m.F(f, k)), b = m.V.row(m.F(f, (k + 1) % 3));
      const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.002)));
      for (int t = 0; t < steps; ++t) add(a + (b - a) * (static_cast<double>(t) / steps));
    }
  // Sectors the cloth does not reach take their neighbours' value before smoothing.
  for (int pass = 0; pass < kSectors; ++pass) {
    bool hole = false;
    for (int s = 0; s < kSectors; ++s)
      if (outer[s] == 0) {
        outer[s] = std::max(outer[(s + 1) % kSectors], outer[(s + kSectors - 1) % kSectors]);
        hole = hole || outer[s] == 0;
      }
    if (!hole) break;
  }
  std::vector<double> r(kSectors, 0.0);
  for (int s = 0; s < kSectors; ++s) {
    for (int d = -5; d <= 5; ++d) r[s] += outer[(s + d + kSectors) % kSectors];
    r[s] /= 11;
  }
  // Topographic prominence on the circle: a peak counts when, walking either way until the
  // profile rises above it again, it falls at least `prominence` below it on both sides.
  int nodes = 0;
  for (int s = 0; s < kSectors; ++s) {
    const double here = r[s];
    if (!(here > r[(s + kSectors - 1) % kSectors] && here >= r[(s + 1) % kSectors])) continue;
    double low[2] = {here, here};
    for (int side = 0; side < 2; ++side) {
      const int dir = side == 0 ? 1 : -1;
      for (int k = 1; k < kSectors; ++k) {
        const double v = r[((s + dir * k) % kSectors + kSectors) % kSectors];
        if (v > here) break;
        low[side] = std::min(low[side], v);
      }
    }
    if (here - std::max(low[0], low[1]) >= prominence) ++nodes;
  }
  return nodes;
}

}  // namespace vfit::sim
