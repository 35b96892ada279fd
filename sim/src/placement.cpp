#include "vfit/sim/placement.hpp"

#include "vfit/core/error.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace vfit::sim {

RowMatrixX3d place_garment(const Garment& g, const body::Body& b, const PlacementOptions& opt) {
  const auto& V = b.skin.V;
  const double y_neck = b.joint("neck").y();
  const double y_hip = 0.5 * (b.joint("l-upper-leg").y() + b.joint("r-upper-leg").y());
  const double shoulder_x = 0.5 * (b.joint("l-shoulder").x() - b.joint("r-shoulder").x());
  // Torso extents between the hips and the shoulders, inside the shoulder joints (no arms).
  double half_w = 0, zmin = 1e9, zmax = -1e9;
  for (int i = 0; i < V.rows(); ++i) {
    if (V(i, 1) < y_hip - 0.1 || V(i, 1) > y_neck || std::abs(V(i, 0)) > shoulder_x) continue;
    half_w = std::max(half_w, std::abs(V(i, 0)));
    zmin = std::min(zmin, V(i, 2));
    zmax = std::max(zmax, V(i, 2));
  }
  const double zc = 0.5 * (zmin + zmax);
  const double ax = half_w + opt.clearance, az = 0.5 * (zmax - zmin) + opt.clearance;
  const double r_wrap = 0.5 * (ax + az);

  RowMatrixX3d X(g.rest.rows(), 3);
  const auto offsets = g.meshed.vertex_offsets();
  for (size_t p = 0; p < g.pattern.panels.size(); ++p) {
    const auto& panel = g.pattern.panels[p];
    const auto& pm = g.meshed.panels[p];
    const double vmax = pm.X.col(1).maxCoeff();
    const std::string& region = panel.placement.region;
    if (region == "torso_front" || region == "torso_back") {
      const double sign = region == "torso_front" ? 1.0 : -1.0;
      for (Eigen::Index i = 0; i < pm.X.rows(); ++i) {
        const double th = std::clamp(pm.X(i, 0) / r_wrap, -0.5 * M_PI, 0.5 * M_PI);
        X.row(offsets[p] + i) << sign * ax * std::sin(th), y_neck - (vmax - pm.X(i, 1)),
            zc + sign * az * std::cos(th);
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
