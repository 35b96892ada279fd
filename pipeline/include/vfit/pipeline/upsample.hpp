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

#include <optional>

namespace vfit::pipeline {

using sim::upsample;
using sim::upsampling_matrix;
using sim::welded_upsampling_matrix;

/// The rule with its garment PCA mapped through U and the fine faces.
learn::Rule upsample_rule(const learn::Rule& coarse, const Eigen::SparseMatrix<double>& U, const RowMatrixX3i& fine_faces);

/// Whether a garment of `vertices` is refined two-level on a meshing of `coarse_vertices`: that
/// meshing has under a quarter of its vertices.
inline bool coarse_enough(int coarse_vertices, int vertices) { return coarse_vertices < vertices / 4; }

/// The coarse space of the two-level refinement (refine/refiner.hpp) for `rule`: the upsampling
/// from `coarse` to `own` when `own` is the rule's mesh (its welded vertices and faces) and
/// `coarse` is coarse enough; else none (the rule is refined directly). Table 1 and the fit
/// report (fit_sizes.hpp) choose their refinement by it.
std::optional<Eigen::SparseMatrix<double>> two_level_space(const learn::Rule& rule, const sim::Garment& coarse, const sim::Garment& own);

}  // namespace vfit::pipeline
