#pragma once
/// \file strain.hpp
/// In-plane strain of a draped garment against its flat pattern, per triangle, in the fabric's
/// grain frame, and the membrane tension it carries.
///
/// Model: the deformation gradient of a triangle, F = [x1 − x0, x2 − x0] · Dm⁻¹ (3×2), maps the
/// rest grain frame (Dm from GarmentRest::rest) to the drape. Its columns a = F·e_u, b = F·e_v
/// are the images of the warp and weft directions: warp strain |a| − 1, weft strain |b| − 1
/// (engineering strains, as CLO's strain map shows them: 0 % = unstretched), shear strain
/// γ = π/2 − ∠(a, b) (rad). Tension (N/m), after the fabric's linear membrane stiffness:
/// T_u = k_warp·max(warp, 0), T_v = k_weft·max(weft, 0), τ = k_shear·γ; compressive normal
/// strains carry no tension (cloth buckles instead: tension-field theory, Wagner / Mansfield).
/// The tension tensor in space is S = T_u ââᵀ + T_v b̂b̂ᵀ + τ(âb̂ᵀ + b̂âᵀ).
#include "vfit/core/garment_rest.hpp"
#include "vfit/core/mesh.hpp"

#include <Eigen/Core>

#include <vector>

namespace vfit::fit {

struct FaceStrain {
  Eigen::VectorXd warp, weft, shear;  ///< per face: strains (fractions; shear in rad)
  std::vector<Eigen::Matrix3d> tension;  ///< per face: the tension tensor S, N/m
  Eigen::VectorXd area;               ///< per face: draped area, m²
  /// The larger of the two stretches (warp, weft), per face: what a strain map shows.
  Eigen::VectorXd stretch() const { return warp.cwiseMax(weft); }
};

/// Strains of the garment at positions X (#V×3, m) with faces F and rest shape `rest`.
FaceStrain face_strain(const RowMatrixX3d& X, const RowMatrixX3i& F, const GarmentRest& rest);

/// Area-weighted mean of per-face values at the vertices (#V).
Eigen::VectorXd to_vertices(const RowMatrixX3i& F, int num_vertices, const Eigen::VectorXd& face_values,
                            const Eigen::VectorXd& face_area);

}  // namespace vfit::fit
