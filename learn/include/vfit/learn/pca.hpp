#pragma once
/// \file pca.hpp
/// Principal component analysis of shapes that share one topology (bodies, drapes): each sample
/// is a flat vector of all vertex coordinates (x0 y0 z0 x1 …, m).
///
/// With far fewer samples N than dimensions D (72 bodies × 40,140 coordinates), the components
/// come from the N×N Gram matrix of the centred data (the "snapshot" method): if
/// (X Xᵀ) u = σ² u then Xᵀ u / σ is a unit principal direction, at O(N²·D) cost.
#include <Eigen/Core>

namespace vfit::learn {

struct Pca {
  Eigen::VectorXd mean;       ///< D
  Eigen::MatrixXd basis;      ///< D × k, orthonormal columns, by decreasing variance
  Eigen::VectorXd variance;   ///< k, variance along each component (m²)
  double total_variance = 0;  ///< sum over all components of the training data

  int dimension() const { return static_cast<int>(mean.size()); }
  int components() const { return static_cast<int>(basis.cols()); }
  /// Share of the training variance the k components explain, in [0, 1].
  double explained() const { return total_variance > 0 ? variance.sum() / total_variance : 1.0; }
  Eigen::VectorXd project(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  Eigen::VectorXd reconstruct(const Eigen::Ref<const Eigen::VectorXd>& coefficients) const;
};

/// Fits k components to the rows of `samples` (N × D). Throws InputError when k > N − 1 … N (the
/// data's rank bound), when N < 2 or when the data are not finite.
Pca fit_pca(const Eigen::Ref<const Eigen::MatrixXd>& samples, int k);

}  // namespace vfit::learn
