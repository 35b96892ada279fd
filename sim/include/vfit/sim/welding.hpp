#pragma once
/// \file welding.hpp
/// The welded garment: every group of stitched vertices (union–find over the seam's vertex
/// pairs) becomes one vertex, so that a drape, a dataset and a learned prediction are one
/// connected surface that cannot open along a seam. The panels stay separate only where the
/// sewing simulation needs them (the stitched model of drape.hpp); everything after the drape
/// (DrapeResult::garment, dataset positions, rules, predictions, refinement) is welded.
#include "vfit/core/mesh.hpp"

#include <Eigen/Sparse>

#include <utility>
#include <vector>

namespace vfit::sim {

struct Welding {
  std::vector<int> of;  ///< per unwelded vertex: its welded vertex (numbered by first occurrence)
  int count = 0;        ///< welded vertices

  int unwelded() const { return static_cast<int>(of.size()); }
  /// Per welded vertex, the mean of the rows of its unwelded vertices (count × 3).
  RowMatrixX3d weld(const RowMatrixX3d& X) const;
  /// Per unwelded vertex, the row of its welded vertex (#of × 3).
  RowMatrixX3d unweld(const RowMatrixX3d& Y) const;
  /// The faces on the welded vertices (same order and count).
  RowMatrixX3i weld_faces(const RowMatrixX3i& F) const;
  /// The count × #of averaging matrix of weld() and its #of × count transpose pattern of unweld().
  Eigen::SparseMatrix<double> weld_matrix() const;
  Eigen::SparseMatrix<double> unweld_matrix() const;
};

/// Welds `n` vertices joined by `pairs` (each pair's two vertices end as one). Throws Error on an
/// index outside [0, n).
Welding make_welding(int n, const std::vector<std::pair<int, int>>& pairs);

}  // namespace vfit::sim
