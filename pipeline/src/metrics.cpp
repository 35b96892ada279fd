#include "vfit/pipeline/metrics.hpp"

#include "vfit/core/error.hpp"

#include <cmath>

namespace vfit::pipeline {

namespace {
void check(Eigen::Index a, Eigen::Index b) {
  if (a != b || a % 3 != 0 || a == 0) throw InputError("metrics: garments of different sizes (" + std::to_string(a) + " vs " + std::to_string(b) + " coordinates)");
}
double highest(const Eigen::Ref<const Eigen::VectorXd>& x) {
  double h = -INFINITY;
  for (Eigen::Index i = 1; i < x.size(); i += 3) h = std::max(h, x[i]);
  return h;
}
}  // namespace

double shape_error(const Eigen::Ref<const Eigen::VectorXd>& a, const Eigen::Ref<const Eigen::VectorXd>& b) {
  check(a.size(), b.size());
  double s = 0;
  for (Eigen::Index i = 0; i < a.size(); i += 3) s += (a.segment<3>(i) - b.segment<3>(i)).norm();
  return s / static_cast<double>(a.size() / 3);
}

double position_error(const Eigen::Ref<const Eigen::VectorXd>& a, const Eigen::Ref<const Eigen::VectorXd>& b) {
  check(a.size(), b.size());
  return std::abs(highest(b) - highest(a));
}

}  // namespace vfit::pipeline
