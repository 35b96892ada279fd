#pragma once
/// \file cloth_model.hpp
/// The mass-spring cloth: lumped masses, stretch/shear springs on mesh edges, quadratic bending
/// on interior edges, and zero-rest-length stitch springs, all from material-space rest shapes
/// and a fabric preset (units: kg, m, N/m, N·m).
///
/// Edge springs: k_e = Y(θ)·A_e / L_e², with A_e the area of the triangles beside
/// the edge (calibrated so that a uniform stretch ε of an isotropic mesh stores about the
/// membrane energy ½·Y·ε²·A), L_e the rest length and Y(θ) = Y_warp·cos⁴θ + Y_weft·sin⁴θ + 4·G·sin²θ·cos²θ the
/// directional stiffness of an orthotropic membrane (θ: angle to the grain, material +y), so
/// oblique edges carry the shear stiffness G.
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
};

struct Bend {
  std::array<int, 4> v;  ///< edge (v0, v1), opposite vertices v2, v3
  Eigen::Vector4d K;     ///< weights, with the stiffness folded in (see energies.hpp)
};

struct ClothModel {
  int num_vertices = 0;
  Eigen::VectorXd mass;            ///< kg per vertex
  std::vector<Spring> springs;     ///< stretch / shear
  std::vector<Bend> bends;
  std::vector<Spring> stitches;    ///< rest length 0
  RowMatrixX3i faces;              ///< the cloth triangles (all panels)
};

/// Builds the model of one or more flat pieces. `rest` holds material coordinates (#V×3, z = 0
/// for flat panels, m), `faces` their triangles; `stitches` vertex pairs are joined by springs of
/// stiffness `stitch_k` (N/m).
ClothModel make_cloth_model(const RowMatrixX3d& rest, const RowMatrixX3i& faces, const Fabric& fabric,
                            const std::vector<std::pair<int, int>>& stitches = {}, double stitch_k = 0.0);

}  // namespace vfit::sim
