#pragma once
/// \file metrics.hpp
/// The error measures of Table 1 (see shared/REFERENCE.md), between a learned garment and the
/// PBS drape of the same body, same vertex order, positions in metres.
#include "vfit/core/mesh.hpp"

#include <Eigen/Core>

namespace vfit::pipeline {

/// Shape error: mean over all garment vertices of the Euclidean distance (m).
double shape_error(const Eigen::Ref<const Eigen::VectorXd>& learned, const Eigen::Ref<const Eigen::VectorXd>& pbs);
/// Position error: |y_PBS − y_learned| of the highest garment vertex of each, along the height
/// axis (+y), m.
double position_error(const Eigen::Ref<const Eigen::VectorXd>& learned, const Eigen::Ref<const Eigen::VectorXd>& pbs);

/// A #V×3 position matrix seen as the flat vector (x0 y0 z0 x1 …) the measures take.
inline Eigen::Map<const Eigen::VectorXd> flat(const RowMatrixX3d& X) { return {X.data(), X.size()}; }

}  // namespace vfit::pipeline
