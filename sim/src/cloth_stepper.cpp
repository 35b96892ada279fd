#include "vfit/sim/cloth_stepper.hpp"

#include "vfit/core/error.hpp"

#include <algorithm>
#include <vector>

namespace vfit::sim {

void ClothStepper::set_state(const RowMatrixX3d& x, const RowMatrixX3d& v, double time) {
  if (x.rows() != model().num_vertices || v.rows() != model().num_vertices)
    throw Error("cloth stepper: state does not match the model");
  check_finite(x, "cloth stepper positions");
  check_finite(v, "cloth stepper velocities");
  state_positions() = x;
  state_velocities() = v;
  state_time() = time;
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

namespace {
/// Largest and mean of max(0, sign·(l − L)/L) over the stretch and shear springs.
std::pair<double, double> spring_deformation(const ClothModel& model, const RowMatrixX3d& x, double sign) {
  double mx = 0, sum = 0;
  for (const auto& s : model.springs) {
    const double e = std::max(0.0, sign * ((x.row(s.i) - x.row(s.j)).norm() - s.rest)) / s.rest;
    mx = std::max(mx, e);
    sum += e;
  }
  return {mx, model.springs.empty() ? 0.0 : sum / model.springs.size()};
}
}  // namespace

std::pair<double, double> ClothStepper::strain() const { return spring_deformation(model(), positions(), 1.0); }

std::pair<double, double> ClothStepper::compression() const { return spring_deformation(model(), positions(), -1.0); }

}  // namespace vfit::sim
