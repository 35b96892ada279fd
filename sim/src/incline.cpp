#include "vfit/sim/incline.hpp"

#include "vfit/core/error.hpp"
#include "vfit/sim/cloth_model.hpp"
#include "vfit/sim/collider.hpp"
#include "vfit/sim/fabric.hpp"
#include "vfit/sim/scene.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace vfit::sim {

namespace {
/// The rotation that tilts `downhill` (horizontal) down by `slope` about the horizontal axis
/// across it.
Eigen::Matrix3d tilt(const InclineScene& s) {
  const Eigen::Vector3d axis = Eigen::Vector3d::UnitY().cross(s.downhill);
  if (!(axis.norm() > 1e-9) || std::abs(s.downhill.y()) > 1e-9) throw Error("incline: the downhill direction must be horizontal");
  return Eigen::AngleAxisd(s.slope, axis.normalized()).toRotationMatrix();
}
}  // namespace

double incline_slide(const InclineScene& s) {
  const Eigen::Matrix3d R = tilt(s);
  // The plane: a square 100 sides wide through the origin, tilted; the cloth stays on its upper side.
  const double half = 50 * s.side;
  TriMesh plane;
  plane.V.resize(4, 3);
  plane.V << -half, 0, -half, half, 0, -half, half, 0, half, -half, 0, half;
  plane.F.resize(2, 3);
  plane.F << 0, 2, 1, 0, 3, 2;
  for (int i = 0; i < 4; ++i) plane.V.row(i) = (R * plane.V.row(i).transpose()).transpose();
  const MeshCollider collider(plane);
  RowMatrixX3d V;
  RowMatrixX3i F;
  make_rectangle(s.side, s.side, s.edge, V, F);
  SimOptions o = s.options;
  o.damping = 0;
  // Released from rest just inside the contact band, on the plane.
  RowMatrixX3d x0(V.rows(), 3);
  for (int i = 0; i < V.rows(); ++i) x0.row(i) = (R * (V.row(i).transpose() + Eigen::Vector3d(0, 0.999 * o.thickness, 0))).transpose();
  ClothSimulator sim(make_cloth_model(V, F, grain_field(V, F, Eigen::Vector3d(0, 0, -1)), load_fabric("cotton_jersey")), x0,
                     {&collider}, o);
  while (sim.time() < s.duration - 1e-9) sim.step();
  return (sim.positions().colwise().mean() - x0.colwise().mean()).dot((R * s.downhill).transpose());
}

double coulomb_slide(const InclineScene& s) {
  const double g = s.options.gravity.norm(), mu = s.options.friction;
  return 0.5 * std::max(0.0, g * (std::sin(s.slope) - mu * std::cos(s.slope))) * s.duration * s.duration;
}

}  // namespace vfit::sim
