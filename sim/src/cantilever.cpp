#include "vfit/sim/cantilever.hpp"

#include "vfit/core/error.hpp"
#include "vfit/core/mesh.hpp"
#include "vfit/sim/cloth_model.hpp"
#include "vfit/sim/scene.hpp"
#include "vfit/sim/static_equilibrium.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

namespace vfit::sim {

double ElasticaTip::chord_angle() const { return std::atan2(-y, x); }

ElasticaTip heavy_elastica(double lambda) {
  if (!(lambda > 0 && lambda <= elastica_max_overhang))
    throw Error("heavy_elastica: the overhang must lie in (0, " + std::to_string(elastica_max_overhang) + "] bending lengths, got " +
                std::to_string(lambda));
  const int n = 4000;
  const double h = lambda / n;
  // State (θ, θ', x, y) along σ = s/c: θ'' = −(λ − σ)·cos θ, x' = cos θ, y' = −sin θ.
  auto f = [lambda](double s, const Eigen::Vector4d& u) {
    return Eigen::Vector4d(u[1], -(lambda - s) * std::cos(u[0]), std::cos(u[0]), -std::sin(u[0]));
  };
  auto shoot = [&](double k0) {
    Eigen::Vector4d u(0, k0, 0, 0);
    for (int i = 0; i < n; ++i) {
      const double s = i * h;
      const Eigen::Vector4d a = f(s, u), b = f(s + h / 2, u + h / 2 * a), c = f(s + h / 2, u + h / 2 * b),
                            d = f(s + h, u + h * c);
      u += h / 6 * (a + 2 * b + 2 * c + d);
    }
    return u;
  };
  // θ'(0) = M(0)/B lies in (0, λ²/2]: no part of the weight hangs farther out than the overhang.
  // θ'(λ) grows with θ'(0), and is 0 for the solution.
  double lo = 0, hi = lambda * lambda / 2;
  for (int it = 0; it < 60; ++it) {
    const double mid = (lo + hi) / 2;
    (shoot(mid)[1] > 0 ? hi : lo) = mid;
  }
  const Eigen::Vector4d u = shoot((lo + hi) / 2);
  ElasticaTip tip;
  tip.x = u[2];
  tip.y = u[3];
  tip.angle = u[0];
  return tip;
}

double elastica_overhang(double chord) {
  const double top = heavy_elastica(elastica_max_overhang).chord_angle();
  if (!(chord > 0 && chord <= top))
    throw Error("elastica_overhang: the chord angle must lie in (0°, " + std::to_string(top * 180 / M_PI) + "°], got " +
                std::to_string(chord * 180 / M_PI) + "°");
  double lo = 0, hi = elastica_max_overhang;  // the chord grows with λ
  while (hi - lo > 1e-9) {
    const double mid = (lo + hi) / 2;
    (heavy_elastica(mid).chord_angle() > chord ? hi : lo) = mid;
  }
  return (lo + hi) / 2;
}

double bending_ratio_from_chord(double chord) { return std::pow(2.0 / elastica_overhang(chord), 3); }

double bending_length(const Fabric& fabric, double g) { return std::cbrt(fabric.bending / (fabric.density * g)); }

namespace {
double face_area(const RowMatrixX3d& V, const RowMatrixX3i& F, int f) {
  const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
  return 0.5 * (b - a).cross(c - a).norm();
}
}  // namespace

CantileverResult cantilever(const Fabric& fabric, const CantileverOptions& o) {
  if (!(o.overhang > 0 && o.width > 0 && o.clamp > 0 && o.edge > 0))
    throw Error("cantilever: overhang, width, clamp and edge must be positive");
  const auto t0 = std::chrono::steady_clock::now();
  RowMatrixX3d V;
  RowMatrixX3i F;
  const double length = o.clamp + o.overhang;
  make_rectangle(length, o.width, o.edge, V, F);  // x ∈ [−length/2, length/2], z across, y = 0
  const double x_edge = -length / 2 + o.clamp, x_tip = length / 2;
  {
    std::vector<std::vector<int>> faces_of(V.rows());
    for (int f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k) faces_of[F(f, k)].push_back(f);
    const Eigen::VectorXd area0 = face_areas(V, F);
    std::vector<int> near;
    for (int i = 0; i < V.rows(); ++i)
      if (std::abs(V(i, 0) - x_edge) < 0.45 * o.edge) near.push_back(i);
    std::sort(near.begin(), near.end(),
              [&](int a, int b) { return std::abs(V(a, 0) - x_edge) < std::abs(V(b, 0) - x_edge); });
    for (int i : near) {
      const double x = V(i, 0);
      V(i, 0) = x_edge;
      for (int f : faces_of[i])
        if (face_area(V, F, f) < 0.2 * area0[f]) {
          V(i, 0) = x;
          break;
        }
    }
  }
  const Eigen::Vector3d along = o.along.normalized(), up = o.up.normalized();
  const Eigen::Vector3d across = up.cross(along).normalized();
  RowMatrixX3d X(V.rows(), 3);
  for (int i = 0; i < V.rows(); ++i) X.row(i) = ((V(i, 0) - x_edge) * along + V(i, 2) * across).transpose();
  const ClothModel model = make_cloth_model(X, F, grain_field(X, F, o.warp_along ? along : across), fabric);
  StaticOptions so;
  so.gravity = -9.81 * up;
  so.tolerance = o.tolerance;
  so.max_iterations = o.max_iterations;
  for (int i = 0; i < V.rows(); ++i)
    if (V(i, 0) <= x_edge) so.pinned.push_back(i);
  const StaticResult r = static_equilibrium(model, X, {}, so);
  CantileverResult out;
  out.vertices = static_cast<int>(V.rows());
  out.iterations = r.iterations;
  out.converged = r.converged;
  int n = 0;
  for (int i = 0; i < V.rows(); ++i)
    if (V(i, 0) >= x_tip - 1e-12) {
      out.tip_along += X.row(i).dot(along.transpose());
      out.tip_up += X.row(i).dot(up.transpose());
      ++n;
    }
  out.tip_along /= n;
  out.tip_up /= n;
  out.chord_angle = std::atan2(-out.tip_up, out.tip_along);
  out.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

double peirce_overhang(const Fabric& fabric, CantileverOptions o, double rel_tol) {
  const double c = bending_length(fabric), target = 41.5 * M_PI / 180;
  auto chord = [&](double l) {
    o.overhang = l;
    return cantilever(fabric, o).chord_angle;
  };
  // The chord angle grows with the overhang; 41.5° lies near l = 2c for a strip that bends as its
  // B says. The bracket widens (at most 6 times) for one that does not.
  double lo = 1.2 * c, hi = 3.0 * c;
  for (int k = 0; chord(lo) > target; ++k) {
    if (k == 6) throw Error("peirce_overhang: the strip's chord exceeds 41.5° even at an overhang of " + std::to_string(lo) + " m");
    hi = lo;
    lo /= 1.5;
  }
  for (int k = 0; chord(hi) < target; ++k) {
    if (k == 6) throw Error("peirce_overhang: the strip's chord stays under 41.5° even at an overhang of " + std::to_string(hi) + " m");
    lo = hi;
    hi *= 1.5;
  }
  while (hi - lo > rel_tol * c) {
    const double mid = (lo + hi) / 2;
    (chord(mid) > target ? hi : lo) = mid;
  }
  return (lo + hi) / 2;
}

}  // namespace vfit::sim
