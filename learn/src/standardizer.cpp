#include "vfit/learn/standardizer.hpp"

namespace vfit::learn {

Eigen::MatrixXd Standardizer::apply(const Eigen::Ref<const Eigen::MatrixXd>& X) const {
  return (X.rowwise() - mean.transpose()).array().rowwise() / scale.transpose().array();
}

Eigen::MatrixXd Standardizer::invert(const Eigen::Ref<const Eigen::MatrixXd>& Z) const {
  return (Z.array().rowwise() * scale.transpose().array()).matrix().rowwise() + mean.transpose();
}

Standardizer fit_standardizer(const Eigen::Ref<const Eigen::MatrixXd>& X) {
  Standardizer s;
  s.mean = X.colwise().mean().transpose();
  s.scale = ((X.rowwise() - s.mean.transpose()).colwise().squaredNorm() / std::max<double>(1.0, X.rows() - 1.0))
                .cwiseSqrt()
                .transpose();
  for (Eigen::Index i = 0; i < s.scale.size(); ++i)
    if (!(s.scale(i) > 1e-12)) s.scale(i) = 1.0;
  return s;
}

}  // namespace vfit::learn
