#pragma once
/// \file upsample.hpp
/// Carrying a garment from a coarse mesh of its pattern to a finer one: every fine vertex lies in
/// a coarse triangle of the same panel in material (pattern) space, and takes the barycentric
/// blend of that triangle's positions. Fine vertices just outside the coarse panel (the coarse
/// outline cuts corners) take the nearest coarse triangle with clamped weights. The map is linear,
/// so a rule learned on the coarse mesh becomes a rule on the fine one by mapping its garment PCA
/// mean and basis (`upsample_rule`): prediction then costs what a rule learned on the fine mesh
/// costs, which is what the timing benchmarks need.
#include "vfit/learn/rule.hpp"
#include "vfit/sim/garment.hpp"

#include <Eigen/Sparse>

namespace vfit::pipeline {

/// The fine × coarse interpolation matrix (rows sum to 1). Throws InputError when the garments
/// are not two meshings of the same pattern (different panel sets).
Eigen::SparseMatrix<double> upsampling_matrix(const sim::Garment& coarse, const sim::Garment& fine);

/// Applies U to #Vc×3 positions.
RowMatrixX3d upsample(const Eigen::SparseMatrix<double>& U, const RowMatrixX3d& coarse);

/// The rule with its garment PCA mapped through U and the fine faces.
learn::Rule upsample_rule(const learn::Rule& coarse, const Eigen::SparseMatrix<double>& U, const RowMatrixX3i& fine_faces);

}  // namespace vfit::pipeline
