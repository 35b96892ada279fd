#pragma once
/// \file refiner.hpp
/// Interpenetration removal after DRAPE (Guan et al., "DRAPE: DRessing Any PErson", SIGGRAPH
/// 2012, §5): the learned garment Ŷ is moved just outside the body by minimising, over the
/// garment vertices Y,
///
///   E(Y) = w_p Σ_{q∈A} ‖s_q Y − (p_q + ε n_q)‖²              (penetration)
///        + w_s Σ_{(i,j)∈edges} ‖(y_i − y_j) − (ŷ_i − ŷ_j)‖²  (smoothness: keep the local shape)
///        + w_d Σ_i ‖y_i − ŷ_i‖²                               (damping: stay near the prediction)
///
/// where q runs over contact points — the vertices and (RefineOptions::edge_points) the edge
/// midpoints, s_q the row of weights that makes point q from the vertices — A holds the points
/// inside the body or closer than the clearance ε to it, p_q is the nearest body point and n_q
/// the body's outward normal there (with RefineOptions::body_points, q also runs over the points
/// where body vertices' normal lines meet garment faces too close above them: s_q the meeting
/// point's barycentric row, its target above the body vertex). E is quadratic; its normal equations
/// (w_s L + w_d I + w_p Σ_A s_qᵀ s_q) Y = w_s L Ŷ + w_d Ŷ + w_p Σ_A s_qᵀ T_q share one sparse SPD
/// matrix for x, y and z (L: the garment's graph Laplacian, D_A: the active-set indicator), solved
/// with CHOLMOD. The pattern is analysed once per garment topology (in the constructor); each
/// solve is a numeric factorisation and three right-hand sides. Correspondences are updated
/// between solves (more solves while a point is still inside, up to `iterations`); a point once
/// active stays active, with its target at its own position once it is clear, so the set cannot
/// oscillate. Then every point still closer than ε is projected out to ε along the body normal
/// (its vertices moved; the push divided by the cosine between that interpolated normal and the
/// distance's gradient, so that one push clears the point), at most ten rounds. A garment already clear of the body is returned
/// unchanged (no solve).
///
/// Two-level variant, for fine meshes: given a coarse space P (fine × coarse interpolation, e.g.
/// from a coarser meshing of the same pattern, pipeline/upsample.hpp), the displacement is sought
/// as u = P z, which turns the solves into coarse ones — (Pᵀ(w_s L + w_d I)P + w_p Σ_A (s_q P)ᵀ(s_q P)) z =
/// w_p Pᵀ Σ_A s_qᵀ (T_q − s_q Ŷ), the constant part assembled once and its pattern analysed once —
/// and the fine residual is removed by the same projection. The smooth, large-scale push comes
/// from the coarse solve, the last millimetres from the projection.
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
  /// Contact points on the edges too, not only the vertices: the midpoint of every edge takes
  /// part in the penetration term (a body feature narrower than a triangle, a nipple or a
  /// shoulder tip, would otherwise pass through the cloth between its vertices). Garment edges
  /// through the body after refinement, 9 test bodies of the main job, sum, on drapes made with
  /// vertex contact: vertices only 296 (T-shirt XL, 5 cm) / 287 (dress M, 5 cm) / 1 / 4 (both
  /// carried to full resolution); with edge midpoints 7 / 9 / 0 / 0; with face centroids as well
  /// 5 / 9 / 0 / 0 at 1.5× the time. On today's edge-contact drapes: 4 / 11 / 0 / 0.
  /// Boundary edges (hems, armholes, the neckline) get contact points at every eighth of their
  /// length: no face lies beyond them for a body point to meet, and a stretched 5 cm hem edge can
  /// span 9 cm of thigh.
  bool edge_points = true;
  /// ε of the edge midpoints and face centroids, m. Below the vertices' clearance: on a convex
  /// body feature a straight garment edge's midpoint lies inside its vertices' offset surface by
  /// the edge's sagitta (a 5 cm edge over a 6 cm radius: 5 mm), so holding it at the full ε lifts
  /// the garment off the shoulders by that much (the simulator's softer contact lets a midpoint
  /// sink into its band).
  double point_clearance = 0.0015;
  bool face_points = false;  ///< the centroid of every face as well
  /// Contact seen from the body as well (core/points_under_cloth.hpp): every body vertex whose
  /// normal line meets a garment face less than `point_clearance` above it (or, up to 1 cm, behind
  /// it: the feature has come through) makes the meeting point a contact point for that solve —
  /// its barycentric weights on the face's three vertices, its target `point_clearance` above the
  /// body vertex along the vertex's normal — and takes part in the final projection (the face's
  /// vertices moved out along that normal). A nipple or a shoulder tip under a 5 cm garment face
  /// can otherwise pass through the face between every vertex and midpoint.
  bool body_points = true;
};

struct RefineResult {
  RowMatrixX3d garment;
  int inside_before = 0, inside_after = 0;  ///< vertices with signed distance < 0 (this class's measure)
  int close_before = 0;                      ///< vertices closer than ε (or inside) before
  int active = 0;                            ///< contact points in the final active set
  int close_points_before = 0, close_points_after = 0;  ///< contact points closer than ε (or inside)
  int projected = 0;                         ///< vertices moved by the final projection (two-level variant)
  int projection_rounds = 0;                 ///< rounds of the final projection that moved vertices
  int body_points_before = 0, body_points_after = 0;  ///< body vertices the garment's faces do not clear (RefineOptions::body_points)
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
  /// The same on a body whose surface was computed before (BodyProximity::surface, e.g. once
  /// for all the sizes of a fit report); its positions must be finite.
  RefineResult refine(const std::shared_ptr<const BodySurface>& body, const RowMatrixX3d& predicted);
  const RefineOptions& options() const;

private:
  struct Impl;
  std::unique_ptr<Impl> m;
};

}  // namespace vfit::refine
