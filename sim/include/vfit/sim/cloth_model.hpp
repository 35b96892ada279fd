#pragma once
/// \file cloth_model.hpp
/// The mass-spring cloth: lumped masses, stretch/shear springs on mesh edges, quadratic bending
/// on interior edges, and zero-rest-length stitch springs, all from material-space rest shapes
/// and a fabric preset (units: kg, m, N/m, N·m).
///
/// Edge springs: k_e = Y(θ)·A_e / L_e², with A_e the area of the triangles beside
/// the edge (calibrated so that a uniform stretch ε of an isotropic mesh stores about the
/// membrane energy ½·Y·ε²·A), L_e the rest length and Y(θ) = Y_warp·cos⁴θ + Y_weft·sin⁴θ + 4·G·sin²θ·cos²θ the
/// directional stiffness of an orthotropic membrane, so oblique edges carry the shear stiffness G.
/// θ is the angle between the rest edge and the warp (grain line) *in the cloth's own plane*: each
/// face carries its grain direction in rest space (`grain_field`), so the same cloth lying in
/// x–y, in x–z or rotated anywhere gets the same springs. (An earlier version read the angle from
/// the rest edge's x and y only, which zeroed the stiffness of every edge along z in a cloth
/// lying in x–z.)
#include "vfit/core/mesh.hpp"
#include "vfit/sim/fabric.hpp"

#include <array>
#include <vector>

namespace vfit::sim {

struct Spring {
  int i, j;
  double rest;        ///< m
  double k;           ///< N/m
  double k2 = 0;      ///< N/m, extra stiffness beyond `limit` stretch (biphasic law)
  double limit = 0;   ///< stretch fraction where the stiffening starts
  double compression = 1;  ///< stiffness factor when compressed (buckling)
  double jamming = 1;      ///< compressive strain beyond which the tensile stiffness returns (1: never)
};

struct Bend {
  std::array<int, 4> v;  ///< edge (v0, v1), opposite vertices v2, v3
  Eigen::Vector4d K;     ///< weights, with the stiffness and `area_share` folded in (see energies.hpp)
  /// The stencil's area over the (A0 + A1)/3 that energies.hpp's weights assume, folded into K
  /// as its square root (cover_faces_with_bending).
  double area_share = 1;
};

struct ClothModel {
  int num_vertices = 0;
  Eigen::VectorXd mass;            ///< kg per vertex
  std::vector<Spring> springs;     ///< stretch / shear
  std::vector<Bend> bends;
  std::vector<Spring> stitches;    ///< rest length 0
  RowMatrixX3i faces;              ///< the cloth triangles (all panels)
};

/// Per-face warp direction: `grain` projected onto each rest triangle's plane and normalised
/// (#F×3). Throws Error when `grain` is (nearly) normal to a face, naming the face.
RowMatrixX3d grain_field(const RowMatrixX3d& rest, const RowMatrixX3i& faces, const Eigen::Vector3d& grain);

/// Builds the model of one or more pieces. `rest` holds the rest shape (#V×3, m; flat panels in
/// any plane), `faces` their triangles and `face_grain` each face's warp direction in rest space
/// (#F×3, tangent to the face; `grain_field` makes one from a single direction);
/// `stitches` vertex pairs are joined by springs of stiffness `stitch_k` (N/m).
ClothModel make_cloth_model(const RowMatrixX3d& rest, const RowMatrixX3i& faces, const RowMatrixX3d& face_grain,
                            const Fabric& fabric, const std::vector<std::pair<int, int>>& stitches = {},
                            double stitch_k = 0.0);

/// Bergou et al.'s stencil of an edge stands for a third of each of its two triangles, (A0 + A1)/3,
/// so a triangle with an edge on the cloth's free border, where no stencil lies, is bent over
/// two thirds of its area only (a 25 mm strip at 4 mm edges loses 4.5 % of its bending area that
/// way; a sewn garment, whose seams' stencils cover the panels' sewn borders, 1.3-1.6 % at 5 cm —
/// its hem, cuffs, neck and armholes — and 0.2-0.3 % at the patterns' own resolution; its
/// panels unsewn 3-5 % and 0.7 %). This scales each stencil to
/// the area A0/n0 + A1/n1 (n_t: the stencils on triangle t's edges), so that the stencils together
/// cover every triangle with a stencil once: the energy of an interior edge is unchanged.
/// `face_rest_area` holds each face's rest area (m²); faces are found by the stencil's vertex
/// triples (v0, v1, v2) and (v0, v1, v3) in `model.faces`. Idempotent: it replaces any earlier
/// share. make_cloth_model and sew_model call it; throws Error if a stencil's triangle is missing.
void cover_faces_with_bending(ClothModel& model, const Eigen::VectorXd& face_rest_area);

/// The vertex pairs that interact through a spring, a stitch or a bending stencil (the
/// off-diagonal blocks of the model's Hessian, for BlockSparsity). `bending_wings` false leaves
/// out each bending stencil's wing pair (v2, v3), the only pair of a stencil that is not a mesh
/// edge (SimOptions::bending_solve).
std::vector<std::pair<int, int>> interaction_pairs(const ClothModel& model, bool bending_wings = true);

}  // namespace vfit::sim
