#include "vfit/sim/cloth_stepper.hpp"

#include <algorithm>
#include <vector>

namespace vfit::sim {

void ClothStepper::weld_stitches() {
  RowMatrixX3d& x = state_positions();
  RowMatrixX3d& v = state_velocities();
  for (int sweep = 0; sweep < 4; ++sweep)
    for (const auto& s : model().stitches) {
      const Eigen::RowVector3d xm = 0.5 * (x.row(s.i) + x.row(s.j)), vm = 0.5 * (v.row(s.i) + v.row(s.j));
      x.row(s.i) = x.row(s.j) = xm;
      v.row(s.i) = v.row(s.j) = vm;
    }
}

double ClothStepper::max_speed() const {
  double v = 0;
  for (int i = 0; i < velocities().rows(); ++i) v = std::max(v, velocities().row(i).norm());
  return v;
}

double ClothStepper::speed_quantile(double q) const {
  std::vector<double> v(velocities().rows());
  for (int i = 0; i < velocities().rows(); ++i) v[i] = velocities().row(i).norm();
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

double ClothStepper::max_stitch_gap() const {
  double g = 0;
  for (const auto& s : model().stitches) g = std::max(g, (positions().row(s.i) - positions().row(s.j)).norm());
  return g;
}

std::pair<double, double> ClothStepper::strain() const {
  double mx = 0, sum = 0;
  for (const auto& s : model().springs) {
    const double e = std::max(0.0, (positions().row(s.i) - positions().row(s.j)).norm() - s.rest) / s.rest;
    mx = std::max(mx, e);
    sum += e;
  }
  return {mx, model().springs.empty() ? 0.0 : sum / model().springs.size()};
}

}  // namespace vfit::sim
