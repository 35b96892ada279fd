#pragma once
/// \file upsample.hpp
/// Carrying a learned rule from a coarse mesh of its pattern to a finer one through the
/// barycentric map of sim/garment_upsampling.hpp. The map is linear, so a rule learned on the
/// coarse mesh becomes a rule on the fine one by mapping its garment PCA
/// mean and basis (`upsample_rule`): prediction then costs what a rule learned on the fine mesh
/// costs, which is what the timing benchmarks need.
#include "vfit/learn/rule.hpp"
#include "vfit/sim/garment_upsampling.hpp"

#include <Eigen/Sparse>

namespace vfit::pipeline {

using sim::upsample;
using sim::upsampling_matrix;
using sim::welded_upsampling_matrix;

/// The rule with its garment PCA mapped through U and the fine faces.
learn::Rule upsample_rule(const learn::Rule& coarse, const Eigen::SparseMatrix<double>& U, const RowMatrixX3i& fine_faces);

}  // namespace vfit::pipeline
