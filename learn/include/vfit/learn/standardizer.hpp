#pragma once
/// \file standardizer.hpp
/// Per-feature standardisation z = (x − mean) / scale, fitted on training rows.
#include <Eigen/Core>

namespace vfit::learn {

struct Standardizer {
  Eigen::VectorXd mean, scale;  ///< scale > 0 (features with no spread keep scale 1)
  Eigen::MatrixXd apply(const Eigen::Ref<const Eigen::MatrixXd>& X) const;   ///< rows
  Eigen::MatrixXd invert(const Eigen::Ref<const Eigen::MatrixXd>& Z) const;  ///< rows
};

Standardizer fit_standardizer(const Eigen::Ref<const Eigen::MatrixXd>& X);

}  // namespace vfit::learn
