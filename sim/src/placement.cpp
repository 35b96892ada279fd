#include "vfit/sim/placement.hpp"

#include "vfit/core/error.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <vector>

namespace vfit::sim {

namespace {

/// What the torso wrap and the flat strategy need of the body, measured once per garment.
struct TorsoFrame {
  double cx = 0;            ///< m, x of the body's mid-plane (between the shoulder landmarks)
  double zc = 0, zmax = 0;  ///< m, the torso's depth centre and front
  double ax = 0, az = 0;    ///< m, the wrap ellipse's semi-axes (torso half-extents + clearance)
  double shoulder_top = 0;  ///< m, height of a panel top placed "above the shoulders"
  std::vector<double> arc;  ///< arc length along the ellipse from θ = 0, tabulated on [0, π/2]
  double quarter = 0;       ///< m, a quarter of the ellipse's perimeter

  /// Inverse of the arc table (beyond the quarter: π/2).
  double theta_of_arc(double s) const {
    const int steps = static_cast<int>(arc.size()) - 1;
    if (s >= quarter) return 0.5 * M_PI;
    const int k = static_cast<int>(std::upper_bound(arc.begin(), arc.end(), s) - arc.begin()) - 1;
    return (k + (s - arc[k]) / (arc[k + 1] - arc[k])) * 0.5 * M_PI / steps;
  }
};

TorsoFrame torso_frame(const BodyShape& b, const PlacementOptions& opt) {
  const TorsoWrapOptions& o = opt.torso;
  const auto& V = b.skin.V;
  const double y_neck = b.landmark("neck").y();
  const double y_hip = 0.5 * (b.landmark("hip_l").y() + b.landmark("hip_r").y());
  const double shoulder_x = 0.5 * (b.landmark("shoulder_l").x() - b.landmark("shoulder_r").x());
  TorsoFrame f;
  // The body's own mid-plane, so that a body shifted sideways gets the same placement, shifted:
  // every body-derived quantity below is relative to it.
  f.cx = 0.5 * (b.landmark("shoulder_l").x() + b.landmark("shoulder_r").x());
  // Torso extents between the hips and the neck, inside the shoulder joints (no arms).
  double half_w = 0, zmin = 1e9, zmax = -1e9;
  for (int i = 0; i < V.rows(); ++i) {
    if (V(i, 1) < y_hip - o.below_hips || V(i, 1) > y_neck || std::abs(V(i, 0) - f.cx) > shoulder_x) continue;
    half_w = std::max(half_w, std::abs(V(i, 0) - f.cx));
    zmin = std::min(zmin, V(i, 2));
    zmax = std::max(zmax, V(i, 2));
  }
  f.zc = 0.5 * (zmin + zmax);
  f.zmax = zmax;
  // Panel tops above the shoulders (the highest skin beside the neck, outside the neck's width,
  // below the neck landmark + shoulder_reach), so that the shoulder seams close over the
  // shoulders instead of pulling the straps against them.
  double y_top = y_neck;
  for (int i = 0; i < V.rows(); ++i)
    if (std::abs(V(i, 0) - f.cx) > o.neck_half_width && std::abs(V(i, 0) - f.cx) < shoulder_x && V(i, 1) < y_neck + o.shoulder_reach &&
        V(i, 2) > zmin && V(i, 2) < zmax)
      y_top = std::max(y_top, V(i, 1));
  f.shoulder_top = y_top + 0.5 * opt.clearance;
  f.ax = half_w + opt.clearance;
  f.az = 0.5 * (zmax - zmin) + opt.clearance;
  // Arc length along the ellipse (x, z) = (ax·sin θ, az·cos θ).
  constexpr int steps = 512;
  f.arc.assign(steps + 1, 0.0);
  for (int k = 1; k <= steps; ++k) {
    const double th = (k - 0.5) * 0.5 * M_PI / steps;
    f.arc[k] = f.arc[k - 1] + std::hypot(f.ax * std::cos(th), f.az * std::sin(th)) * 0.5 * M_PI / steps;
  }
  f.quarter = f.arc[steps];
  return f;
}

/// Height of the panel's top: its `top` landmark + offset, or above the shoulders.
double panel_top(const patterns::Placement& p, const BodyShape& b, const TorsoFrame& f) {
  return (p.top.empty() ? f.shoulder_top : b.landmark(p.top).y()) + p.top_offset;
}

/// The torso wrap of one panel (rest coordinates `P`, metres) into rows `out`.
void place_torso_wrap(const patterns::RowMatrixX2d& P, double sign, double y_top, const TorsoFrame& f, const TorsoWrapOptions& o,
                      Eigen::Ref<RowMatrixX3d> out) {
  const double vmax = P.col(1).maxCoeff();
  // Horizontal material distance maps to arc length on the ellipse (no stretch or squeeze round
  // the sides). Where the panel is wider than the quarter ellipse (a flared skirt, a wide size),
  // the ellipse grows there, so that front and back still meet at the side seams: the growth
  // needed per band of height, spread as a cone whose semi-axis changes by at most max_flare.
  const double y0 = P.col(1).minCoeff(), band = o.band, slope = o.max_flare;
  const int bands = static_cast<int>((vmax - y0) / band) + 1;
  auto band_of = [&](double y) { return std::clamp(static_cast<int>((y - y0) / band), 0, bands - 1); };
  std::vector<double> need(bands, 1.0), smooth(bands, 1.0);
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    double& s = need[band_of(P(i, 1))];
    s = std::max(s, std::abs(P(i, 0)) / f.quarter);
  }
  for (int k = 0; k < bands; ++k)
    for (int l = 0; l < bands; ++l) smooth[k] = std::max(smooth[k], need[l] - slope * std::abs(k - l) * band / f.ax);
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    const double t = std::clamp((P(i, 1) - y0) / band - 0.5, 0.0, bands - 1.0);
    const int k = std::min(static_cast<int>(t), bands - 2 < 0 ? 0 : bands - 2);
    const double scale = bands > 1 ? smooth[k] + (t - k) * (smooth[k + 1] - smooth[k]) : smooth[0];
    const double th = std::copysign(f.theta_of_arc(std::abs(P(i, 0)) / scale), P(i, 0));
    out.row(i) << f.cx + sign * scale * f.ax * std::sin(th), y_top - (vmax - P(i, 1)), f.zc + sign * scale * f.az * std::cos(th);
  }
}

/// The limb tube of one panel around the axis a → b.
void place_limb_tube(const patterns::RowMatrixX2d& P, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const RowMatrixX3d& V,
                     double clearance, const LimbTubeOptions& o, Eigen::Ref<RowMatrixX3d> out) {
  const double vmax = P.col(1).maxCoeff();
  const Eigen::Vector3d d = (b - a).normalized();
  Eigen::Vector3d up = Eigen::Vector3d::UnitY() - d.y() * d;
  up.normalize();
  const Eigen::Vector3d w = d.cross(up);
  // Limb radius: mean distance of the limb's skin to the axis, over the middle of the axis.
  double r_limb = 0;
  int count = 0;
  const double len = (b - a).norm();
  for (int i = 0; i < V.rows(); ++i) {
    const Eigen::Vector3d q = V.row(i).transpose() - a;
    const double s = q.dot(d);
    if (s < o.radius_from * len || s > o.radius_to * len) continue;
    const double r = (q - s * d).norm();
    if (r < o.max_radius) {
      r_limb += r;
      ++count;
    }
  }
  r_limb = count ? r_limb / count : o.fallback_radius;
  const double half_width = 0.5 * (P.col(0).maxCoeff() - P.col(0).minCoeff());
  const double r = std::max(r_limb + clearance, half_width / (o.cover * M_PI));
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    const double th = P(i, 0) / r;
    const Eigen::Vector3d axis = a + d * (vmax - P(i, 1));
    out.row(i) = (axis + r * (std::cos(th) * up - std::sin(th) * w)).transpose();
  }
}

/// The flat strategy: the panel as drawn, facing +z in front of the torso.
void place_flat(const patterns::RowMatrixX2d& P, double y_top, const TorsoFrame& f, double clearance, Eigen::Ref<RowMatrixX3d> out) {
  const double vmax = P.col(1).maxCoeff();
  for (Eigen::Index i = 0; i < P.rows(); ++i) out.row(i) << f.cx + P(i, 0), y_top - (vmax - P(i, 1)), f.zmax + clearance;
}

}  // namespace

PlacementStrategy placement_strategy(const std::string& wrap) {
  if (wrap == "cylinder_front") return PlacementStrategy::TorsoWrapFront;
  if (wrap == "cylinder_back") return PlacementStrategy::TorsoWrapBack;
  if (wrap == "cylinder_arm") return PlacementStrategy::LimbTube;
  if (wrap == "flat") return PlacementStrategy::Flat;
  throw Error("unknown placement wrap '" + wrap + "' (cylinder_front, cylinder_back, cylinder_arm, flat)");
}

RowMatrixX3d place_garment(const Garment& g, const BodyShape& b, const PlacementOptions& opt) {
  const TorsoFrame frame = torso_frame(b, opt);
  RowMatrixX3d X(g.rest.rows(), 3);
  const auto offsets = g.meshed.vertex_offsets();
  for (size_t p = 0; p < g.pattern.panels.size(); ++p) {
    const auto& panel = g.pattern.panels[p];
    const patterns::RowMatrixX2d& P = g.meshed.panels[p].X;
    auto out = X.middleRows(offsets[p], P.rows());
    const patterns::Placement& where = panel.placement;
    try {
      const PlacementStrategy strategy = placement_strategy(where.wrap);
      switch (strategy) {
        case PlacementStrategy::TorsoWrapFront:
        case PlacementStrategy::TorsoWrapBack:
          place_torso_wrap(P, strategy == PlacementStrategy::TorsoWrapFront ? 1.0 : -1.0, panel_top(where, b, frame), frame,
                           opt.torso, out);
          break;
        case PlacementStrategy::LimbTube: {
          const auto axis = opt.limb.axes.find(where.region);
          if (axis == opt.limb.axes.end()) throw Error("region '" + where.region + "' has no limb axis");
          place_limb_tube(P, b.landmark(axis->second[0]), b.landmark(axis->second[1]), b.skin.V, opt.clearance, opt.limb, out);
          break;
        }
        case PlacementStrategy::Flat: place_flat(P, panel_top(where, b, frame), frame, opt.clearance, out); break;
      }
    } catch (const Error& e) {
      throw Error("placement of panel '" + panel.name + "': " + e.what());
    }
  }
  return X;
}

}  // namespace vfit::sim
