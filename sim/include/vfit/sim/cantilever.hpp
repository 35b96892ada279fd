#pragma once
/// \file cantilever.hpp
/// Peirce's cantilever, the textile bending test (Peirce 1930, "The 'handle' of cloth as a
/// measurable quantity", J. Textile Inst. 21, T377; BS 3356 / ASTM D1388): a strip held flat
/// at one end overhangs by l and bends under its own weight w = ρ·g (N/m²). Its shape is the
/// heavy elastica
///
///     B·θ''(s) = −w·(l − s)·cos θ(s),   θ(0) = 0,   θ'(l) = 0
///
/// (θ the angle below the horizontal, s the arc length from the clamp edge, B the bending
/// rigidity in N·m), which depends on l only through λ = l/c, c = (B/w)^(1/3) being the
/// fabric's *bending length*. The standard slides the strip out until the chord from the clamp
/// edge to the tip falls 41.5° below the horizontal and reports c = l/2.
///
/// `heavy_elastica` integrates the ODE (RK4, shooting on θ'(0)) — the independent reference —
/// and `cantilever` solves the same strip with the simulator: a CGAL meshing of the rectangle
/// (as the patterns are meshed), the clamped part pinned, the static equilibrium found by
/// Newton's method (static_equilibrium.hpp). bench_cantilever reports both for the shipped
/// fabrics; tests/sim/test_cantilever.cpp checks them against each other and in other frames.
#include "vfit/sim/fabric.hpp"

#include <Eigen/Core>

namespace vfit::sim {

/// The heavy elastica's free end, lengths in units of the bending length c.
struct ElasticaTip {
  double x = 0;      ///< along the clamp's direction, from the clamp edge
  double y = 0;      ///< vertical, up (negative: below the clamp)
  double angle = 0;  ///< rad, the tip's slope below the horizontal
  /// rad, the chord from the clamp edge to the tip below the horizontal (41.5° at λ = 2, BS 3356)
  double chord_angle() const;
};

/// The longest overhang heavy_elastica solves, in bending lengths (the chord then falls 79.8°).
/// Beyond it the tip hangs within half a degree of the vertical and shooting from the clamp is
/// ill-conditioned: it lands on curled branches (measured: at λ = 5 a "tip" above the clamp).
inline constexpr double elastica_max_overhang = 4.5;

/// The cantilever of overhang λ = l/c. Throws Error unless 0 < λ ≤ elastica_max_overhang.
ElasticaTip heavy_elastica(double lambda);

/// The overhang λ = l/c at which the heavy elastica's chord falls `chord` rad below the
/// horizontal: the inverse of heavy_elastica(λ).chord_angle() (bisection to 1e-9 in λ). Throws
/// Error unless 0 < chord ≤ the chord at elastica_max_overhang (79.8°).
double elastica_overhang(double chord);

/// The bending rigidity, as a share of B, with which the heavy elastica bends as far as a strip
/// whose chord falls `chord` at the standard's overhang l = 2c: (2/λ)³, λ = elastica_overhang(chord)
/// (1 for a strip that bends as its B says, below 1 for a softer one). One solve on one meshing,
/// where the 41.5° rule (peirce_overhang) meshes a strip for each overhang it tries.
double bending_ratio_from_chord(double chord);

/// c = (B / (ρ·g))^(1/3), m: the fabric's bending length under gravity `g` (m/s²).
double bending_length(const Fabric& fabric, double g = 9.81);

struct CantileverOptions {
  double overhang = 0.05;  ///< m, l
  double width = 0.025;    ///< m (BS 3356's strips are 25 mm wide)
  double clamp = 0.02;     ///< m of strip held flat behind the clamp edge
  double edge = 0.002;     ///< m, target edge length of the meshing
  /// The strip's direction and the vertical (gravity is −9.81·up): the same strip in any frame.
  Eigen::Vector3d along{1, 0, 0}, up{0, 1, 0};
  /// The warp along the strip (true) or across it; the model's bending rigidity is isotropic.
  bool warp_along = true;
  double tolerance = 1e-4;  ///< StaticOptions::tolerance, share of a vertex's weight
  int max_iterations = 400;
};

struct CantileverResult {
  double tip_along = 0, tip_up = 0;  ///< m, the free end's mean position from the clamp edge
  double chord_angle = 0;            ///< rad, below the horizontal
  int vertices = 0, iterations = 0;
  bool converged = false;
  double wall_time = 0;  ///< s
};

/// The strip of `fabric` solved to its static equilibrium. The meshing's vertices within 0.45
/// edge lengths of the clamp edge are moved onto it (nearest first, none that would flatten one of
/// its faces below a fifth of its area), so the overhang starts on a line of vertices. Throws
/// Error for a non-positive size or edge.
CantileverResult cantilever(const Fabric& fabric, const CantileverOptions& options);

/// BS 3356: the overhang (m) at which the simulated strip's chord falls 41.5° (bisection to
/// `rel_tol` of the bending length, from [1.2c, 3c], widened by 1.5× at a time where the chord at
/// an end is already past, or not yet at, 41.5°); the measured bending length is half of it.
/// Throws Error when six widenings do not bracket it.
double peirce_overhang(const Fabric& fabric, CantileverOptions options, double rel_tol = 1e-3);

}  // namespace vfit::sim
