#pragma once
/// \file refiner.hpp
/// Interpenetration removal after DRAPE (Guan et al., "DRAPE: DRessing Any PErson", SIGGRAPH
/// 2012, §5): the learned garment Ŷ is moved just outside the body by minimising, over the
/// garment vertices Y,
///
///   E(Y) = w_p Σ_{i∈A} ‖y_i − (p_i + ε n_i)‖²                (penetration)
///        + w_s Σ_{(i,j)∈edges} ‖(y_i − y_j) − (ŷ_i − ŷ_j)‖²  (smoothness: keep the local shape)
///        + w_d Σ_i ‖y_i − ŷ_i‖²                               (damping: stay near the prediction)
///
/// where A holds the vertices inside the body or closer than the clearance ε to it, p_i is the
/// nearest body point and n_i the body's outward normal there. E is quadratic; its normal
/// equations (w_s L + w_d I + w_p D_A) Y = w_s L Ŷ + w_d Ŷ + w_p D_A T share one sparse SPD
/// matrix for x, y and z (L: the garment's graph Laplacian, D_A: the active-set indicator), solved
/// with CHOLMOD. The pattern is analysed once per garment topology (in the constructor); each
/// solve is a numeric factorisation and three right-hand sides. Correspondences are updated
/// between solves; a vertex once active stays active, with its target at its own position once it
/// is clear, so the set cannot oscillate. A garment already clear of the body is returned
/// unchanged (no solve).
///
/// Two-level variant, for fine meshes: given a coarse space P (fine × coarse interpolation, e.g.
/// from a coarser meshing of the same pattern, pipeline/upsample.hpp), the displacement is sought
/// as u = P z, which turns the solves into coarse ones — (Pᵀ(w_s L + w_d I)P + w_p PᵀD_A P) z =
/// w_p PᵀD_A (T − Ŷ), the constant part assembled once and its pattern analysed once — and the
/// fine residual is removed by projecting every vertex still closer than ε out to ε along the
/// body normal. The smooth, large-scale push comes from the coarse solve, the last millimetres
/// from the projection; no vertex is left inside.
#include "vfit/core/mesh.hpp"
#include "vfit/refine/body_proximity.hpp"

#include <Eigen/Sparse>

#include <memory>

namespace vfit::refine {

struct RefineOptions {
  double clearance = 0.003;     ///< ε, m: vertices closer than this to the body are pushed out to it
  double w_penetration = 1e3;   ///< w_p, per active vertex (1/m² · energy units)
  double w_smoothness = 10;     ///< w_s, per edge
  double w_damping = 1;         ///< w_d, per vertex
  int iterations = 2;           ///< solves (correspondences updated between them)
};

struct RefineResult {
  RowMatrixX3d garment;
  int inside_before = 0, inside_after = 0;  ///< vertices with signed distance < 0 (this class's measure)
  int close_before = 0;                      ///< vertices closer than ε (or inside) before
  int active = 0;                            ///< vertices in the final active set
  int projected = 0;                         ///< vertices moved by the final projection (two-level variant)
  int solves = 0;
  double time = 0;                           ///< s, wall
  double time_proximity = 0, time_factor = 0, time_solve = 0;  ///< s, the parts of `time`
};

class Refiner {
public:
  /// Analyses the garment and body topologies once. With `coarse_space` (#Vg × #Vc, rows summing
  /// to 1) the two-level variant is used.
  Refiner(const RowMatrixX3i& garment_faces, const RowMatrixX3i& body_faces, const RefineOptions& options = {},
          const Eigen::SparseMatrix<double>* coarse_space = nullptr);
  ~Refiner();
  Refiner(Refiner&&) noexcept;
  Refiner& operator=(Refiner&&) noexcept;
  /// Refines `predicted` (#Vg×3, m) against `body` (#Vb×3, m). Throws InputError for a
  /// mismatched vertex count or non-finite positions.
  RefineResult refine(const RowMatrixX3d& body, const RowMatrixX3d& predicted);
  const RefineOptions& options() const;

private:
  struct Impl;
  std::unique_ptr<Impl> m;
};

}  // namespace vfit::refine
