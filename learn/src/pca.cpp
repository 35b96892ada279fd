#include "vfit/learn/pca.hpp"

#include "vfit/core/error.hpp"
#include "vfit/core/mesh.hpp"

#include <Eigen/Eigenvalues>

namespace vfit::learn {

Eigen::VectorXd Pca::project(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  if (x.size() != mean.size())
    throw InputError("PCA projection: the sample has " + std::to_string(x.size()) + " values, the model " +
                     std::to_string(mean.size()));
  return basis.transpose() * (x - mean);
}

Eigen::VectorXd Pca::reconstruct(const Eigen::Ref<const Eigen::VectorXd>& c) const {
  if (c.size() != basis.cols()) throw InputError("PCA reconstruction: wrong number of coefficients");
  return mean + basis * c;
}

Pca fit_pca(const Eigen::Ref<const Eigen::MatrixXd>& X, int k) {
  const Eigen::Index n = X.rows();
  if (n < 2) throw InputError("PCA needs at least 2 samples");
  if (k < 1 || k > n) throw InputError("PCA: " + std::to_string(k) + " components from " + std::to_string(n) + " samples");
  check_finite(X, "PCA samples");
  Pca p;
  p.mean = X.colwise().mean().transpose();
  const Eigen::MatrixXd C = X.rowwise() - p.mean.transpose();
  const Eigen::MatrixXd G = C * C.transpose();  // N × N
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(G);
  const Eigen::VectorXd ev = eig.eigenvalues().reverse();  // decreasing
  const Eigen::MatrixXd U = eig.eigenvectors().rowwise().reverse();
  p.total_variance = ev.cwiseMax(0.0).sum() / double(n - 1);
  p.basis.resize(X.cols(), k);
  p.variance.resize(k);
  for (int i = 0; i < k; ++i) {
    const double s2 = std::max(ev(i), 0.0);
    p.variance(i) = s2 / double(n - 1);
    if (s2 > 1e-300) {
      p.basis.col(i) = C.transpose() * U.col(i) / std::sqrt(s2);
    } else {
      p.basis.col(i).setZero();  // rank-deficient data: a zero direction carries nothing
    }
  }
  return p;
}

}  // namespace vfit::learn
