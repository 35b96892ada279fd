#include "vfit/sim/placement.hpp"

#include "vfit/core/error.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <vector>

namespace vfit::sim {

RowMatrixX3d place_garment(const Garment& g, const body::Body& b, const PlacementOptions& opt) {
  const auto& V = b.skin.V;
  const double y_neck = b.joint("neck").y();
  const double y_hip = 0.5 * (b.joint("l-upper-leg").y() + b.joint("r-upper-leg").y());
  const double shoulder_x = 0.5 * (b.joint("l-shoulder").x() - b.joint("r-shoulder").x());
  // The body's own mid-plane (between the shoulder joints), so that a body shifted sideways
  // gets the same placement, shifted: every body-derived quantity below is relative to it.
  const double cx = 0.5 * (b.joint("l-shoulder").x() + b.joint("r-shoulder").x());
  // Torso extents between the hips and the shoulders, inside the shoulder joints (no arms).
  double half_w = 0, zmin = 1e9, zmax = -1e9;
  for (int i = 0; i < V.rows(); ++i) {
    if (V(i, 1) < y_hip - 0.1 || V(i, 1) > y_neck || std::abs(V(i, 0) - cx) > shoulder_x) continue;
    half_w = std::max(half_w, std::abs(V(i, 0) - cx));
    zmin = std::min(zmin, V(i, 2));
    zmax = std::max(zmax, V(i, 2));
  }
  const double zc = 0.5 * (zmin + zmax);
  // The panel tops go above the shoulders (the highest skin beside the neck, outside the head's
  // width, below the neck joint + 15 cm), so that the shoulder seams close over the shoulders
  // instead of pulling the straps against them.
  double y_top = y_neck;
  for (int i = 0; i < V.rows(); ++i)
    if (std::abs(V(i, 0) - cx) > 0.09 && std::abs(V(i, 0) - cx) < shoulder_x && V(i, 1) < y_neck + 0.15 && V(i, 2) > zmin && V(i, 2) < zmax)
      y_top = std::max(y_top, V(i, 1));
  y_top += 0.5 * opt.clearance;
  const double ax = half_w + opt.clearance, az = 0.5 * (zmax - zmin) + opt.clearance;
  // Arc length along the ellipse (x, z) = (ax·sin θ, az·cos θ) from θ = 0, tabulated on
  // [0, π/2]; theta_of_arc inverts it (beyond the quarter: π/2).
  constexpr int steps = 512;
  std::vector<double> arc(steps + 1, 0.0);
  for (int k = 1; k <= steps; ++k) {
    const double th = (k - 0.5) * 0.5 * M_PI / steps;
    arc[k] = arc[k - 1] + std::hypot(ax * std::cos(th), az * std::sin(th)) * 0.5 * M_PI / steps;
  }
  const double quarter = arc[steps];
  auto theta_of_arc = [&](double s) {
    if (s >= quarter) return 0.5 * M_PI;
    const int k = static_cast<int>(std::upper_bound(arc.begin(), arc.end(), s) - arc.begin()) - 1;
    return (k + (s - arc[k]) / (arc[k + 1] - arc[k])) * 0.5 * M_PI / steps;
  };

  RowMatrixX3d X(g.rest.rows(), 3);
  const auto offsets = g.meshed.vertex_offsets();
  for (size_t p = 0; p < g.pattern.panels.size(); ++p) {
    const auto& panel = g.pattern.panels[p];
    const auto& pm = g.meshed.panels[p];
    const double vmax = pm.X.col(1).maxCoeff();
    const std::string& region = panel.placement.region;
    const std::string& wrap = panel.placement.wrap;
    const bool torso = region == "torso_front" || region == "torso_back";
    const bool arm = region == "arm_left" || region == "arm_right";
    // The wrap picks the strategy; the region names where it goes. They must agree.
    if (!((torso && (wrap == "cylinder_front" || wrap == "cylinder_back")) || (arm && wrap == "cylinder_arm")))
      throw Error("placement of panel '" + panel.name + "': region '" + region + "' cannot take wrap '" + wrap +
                  "' (torso_front/torso_back: cylinder_front or cylinder_back; arm_left/arm_right: cylinder_arm)");
    if (torso) {
      const double sign = wrap == "cylinder_front" ? 1.0 : -1.0;
      // Horizontal material distance maps to arc length on the ellipse (no stretch or squeeze
      // round the sides). Where the panel is wider than the quarter ellipse (a flared skirt,
      // a wide size), the ellipse grows there, so that front and back still meet at the side
      // seams: the growth needed per 1 cm of height, spread as a cone whose semi-axis changes
      // by at most 0.3 cm per cm of height (4 % vertical stretch at most).
      const double y0 = pm.X.col(1).minCoeff(), band = 0.01, slope = 0.3;
      const int bands = static_cast<int>((vmax - y0) / band) + 1;
      auto band_of = [&](double y) { return std::clamp(static_cast<int>((y - y0) / band), 0, bands - 1); };
      std::vector<double> need(bands, 1.0), smooth(bands, 1.0);
      for (Eigen::Index i = 0; i < pm.X.rows(); ++i) {
        double& s = need[band_of(pm.X(i, 1))];
        s = std::max(s, std::abs(pm.X(i, 0)) / quarter);
      }
      for (int k = 0; k < bands; ++k)
        for (int l = 0; l < bands; ++l) smooth[k] = std::max(smooth[k], need[l] - slope * std::abs(k - l) * band / ax);
      for (Eigen::Index i = 0; i < pm.X.rows(); ++i) {
        const double t = std::clamp((pm.X(i, 1) - y0) / band - 0.5, 0.0, bands - 1.0);
        const int k = std::min(static_cast<int>(t), bands - 2 < 0 ? 0 : bands - 2);
        const double scale = bands > 1 ? smooth[k] + (t - k) * (smooth[k + 1] - smooth[k]) : smooth[0];
        const double th = std::copysign(theta_of_arc(std::abs(pm.X(i, 0)) / scale), pm.X(i, 0));
        X.row(offsets[p] + i) << cx + sign * scale * ax * std::sin(th), y_top - (vmax - pm.X(i, 1)),
            zc + sign * scale * az * std::cos(th);
      }
    } else {
      const bool left = region == "arm_left";
      const Eigen::Vector3d sh = b.joint(left ? "l-shoulder" : "r-shoulder"), el = b.joint(left ? "l-elbow" : "r-elbow");
      const Eigen::Vector3d d = (el - sh).normalized();
      Eigen::Vector3d up = Eigen::Vector3d::UnitY() - d.y() * d;
      up.normalize();
      const Eigen::Vector3d w = d.cross(up);
      // Upper-arm radius: mean distance of the arm's skin to the bone, shoulder to elbow.
      double r_arm = 0;
      int count = 0;
      const double len = (el - sh).norm();
      for (int i = 0; i < V.rows(); ++i) {
        const Eigen::Vector3d q = V.row(i).transpose() - sh;
        const double s = q.dot(d);
        if (s < 0.3 * len || s > 0.8 * len) continue;
        const double r = (q - s * d).norm();
        if (r < 0.12) {
          r_arm += r;
          ++count;
        }
      }
      r_arm = count ? r_arm / count : 0.05;
      const double half_width = 0.5 * (pm.X.col(0).maxCoeff() - pm.X.col(0).minCoeff());
      const double r = std::max(r_arm + opt.clearance, half_width / (0.9 * M_PI));
      for (Eigen::Index i = 0; i < pm.X.rows(); ++i) {
        const double th = pm.X(i, 0) / r;
        const Eigen::Vector3d axis = sh + d * (vmax - pm.X(i, 1));
        X.row(offsets[p] + i) = (axis + r * (std::cos(th) * up - std::sin(th) * w)).transpose();
      }
    }
  }
  return X;
}

}  // namespace vfit::sim
