#pragma once
/// \file sewn_model.hpp
/// The garment once its seams are closed: every group of stitched vertices merged into one
/// (union–find over the stitches), so that the drape under gravity has no stitch springs to
/// stretch and its seams stay shut exactly. Springs and bends are carried over; the two
/// springs of a seam edge (one per panel) add up to the stiffness of an interior edge
/// (k_e ∝ the area beside the edge); each seam edge gets the quadratic bending stencil across
/// it (Bergou et al. 2006) with its rest state unfolded flat from the two panels' triangles,
/// so a seam bends like the cloth beside it instead of acting as a hinge.
#include "vfit/sim/cloth_model.hpp"
#include "vfit/sim/welding.hpp"

#include <vector>

namespace vfit::sim {

struct SewnModel {
  ClothModel model;            ///< on the merged vertices, no stitches
  Welding welding;             ///< garment vertex → merged vertex (the garment's own welding)
  /// Per merged vertex, the mean of the rows of its garment vertices (#merged × 3).
  RowMatrixX3d gather(const RowMatrixX3d& X) const { return welding.weld(X); }
  /// Per garment vertex, the row of its merged vertex (#garment × 3).
  RowMatrixX3d scatter(const RowMatrixX3d& Y) const { return welding.unweld(Y); }
};

/// Merges the stitched vertices of `model` (built by make_cloth_model from `rest` and `fabric`).
SewnModel sew_model(const ClothModel& model, const RowMatrixX3d& rest, const Fabric& fabric);

}  // namespace vfit::sim
