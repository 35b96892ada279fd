#pragma once
/// \file garment_upsampling.hpp
/// Carrying a garment from a coarse meshing of its pattern to a finer one: every fine vertex
/// lies in a coarse triangle of the same panel in material (pattern) space, and takes the
/// barycentric blend of that triangle's positions. Fine vertices just outside the coarse panel
/// (the coarse outline cuts corners) take the nearest coarse triangle with clamped weights.
/// Used by the coarse-to-fine drape (drape.hpp) and to carry learned rules to the patterns' own
/// resolution (pipeline/upsample.hpp).
#include "vfit/sim/garment.hpp"

#include <Eigen/Sparse>

namespace vfit::sim {

/// The fine × coarse interpolation matrix (rows sum to 1). Throws InputError when the garments
/// are not two meshings of the same pattern (different panel sets).
Eigen::SparseMatrix<double> upsampling_matrix(const Garment& coarse, const Garment& fine);

/// The same between the welded garments (garment.hpp): welded fine × welded coarse, G_f·U·S_c
/// (S_c copies each welded coarse vertex to its seam copies, G_f averages the fine copies).
Eigen::SparseMatrix<double> welded_upsampling_matrix(const Garment& coarse, const Garment& fine);

/// Applies U to #Vc×3 positions.
RowMatrixX3d upsample(const Eigen::SparseMatrix<double>& U, const RowMatrixX3d& coarse);

}  // namespace vfit::sim
