#pragma once
/// \file continuation.hpp
/// Shape continuation: a garment size is sewn and draped once, from scratch, on a fixed
/// reference body; every other body's drape starts from that reference drape while the body
/// morphs from the reference shape to the target (vertices interpolated linearly, contact on
/// the moving body, a fixed number of implicit steps per stage: quasi-static), then settles on
/// the target under the usual rest rule.
///
/// Why: a drape sewn from scratch depends chaotically on its start (a 0.01 mm body shift picks
/// another fold pattern and moves the dress 2 mm on average), so learned rules fit simulator
/// noise. A continued drape follows one fold pattern, and every decision along the way (stages,
/// steps, step length, settle time) is fixed in advance, so the drape follows the body; it
/// depends only on the body, the garment size and the reference, never on which other bodies
/// are in a dataset. (Measured, README "Noise floor": shifts no longer move it at all, but a
/// weight-slider nudge of 0.005 still moves it 0.9–1.4 mm on average: some folds switch.)
/// This is the classical continuation (homotopy) method for equilibrium paths (Allgower & Georg 1990, "Numerical Continuation Methods"), as used for
/// garment retargeting by Brouet et al. 2012 ("Design preserving garment transfer"): move the
/// obstacle in small steps and let the cloth follow.
///
/// The datasets' reference body is the model's default female body (BodyParams{}, made by the
/// caller: 1.49 m, bust 79.5 cm, waist 61.4 cm, hips 84.6 cm as measured — at the S/M class
/// boundary, inside the dataset's range), the same for every garment size.
#include "vfit/sim/drape.hpp"

namespace vfit::sim {

/// (ContinuationOptions, the schedule, is in drape.hpp: DrapeOptions::continuation.)

/// The reference drape: a body and a garment draped on it, at the mesh that is continued (the
/// coarse meshing when the garment drapes coarse to fine, else its own).
struct DrapeReference {
  TriMesh body;           ///< the reference body's skin (the dataset's topology)
  Garment continued;      ///< the continued mesh (continued_garment), made once for every drape
  RowMatrixX3d garment;   ///< #welded×3, m, positions of the continued mesh's welded vertices
  DrapeResult drape;      ///< the from-scratch drape it came from (statistics)
};

/// The mesh a garment is continued at: coarse_garment(g, options) or g itself.
Garment continued_garment(const Garment& g, const DrapeOptions& options);

/// Sews and drapes `g` from scratch on `reference_body` (at the continued mesh), settling for up
/// to 60 s simulated (or options.rest.max_time if longer). Throws Error when that drape is not
/// usable as a reference (seams open, not at rest, vertices inside).
DrapeReference make_drape_reference(const Garment& g, const BodyShape& reference_body, const DrapeOptions& options = {});

/// A reference from a welded drape of `g` at any meshing of its pattern: positions at the continued
/// mesh directly, or (another meshing) the least-squares coarse positions whose barycentric
/// carry best reproduces them (garment_upsampling.hpp).
DrapeReference reference_from_positions(const Garment& g, const RowMatrixX3d& positions, const TriMesh& body,
                                        const DrapeOptions& options = {});

/// ContinuationOptions::transfer's start: a drape `garment` (#V×3, m) on the skin `from` carried
/// to the skin of the same topology whose vertices are `to`. Each garment vertex is attached to
/// its closest point q on `from` (a face, its barycentric weights w) and put at the same weights
/// on `to`, its offset p − q turned by the w-blend of the face's three vertex rotations (each skin
/// vertex's frame, its normal and a tangent towards a neighbour, from `from` to `to`): a fixed
/// linear blend of `to`'s vertices plus a turned offset, so the start is a smooth function of the
/// target body, the drape itself when `to` is `from`, moved rigidly with a rigidly moved skin, and
/// continuous in the reference drape too (until stop 44 the offset turned with the frame of the
/// face that won a tie between faces sharing q's edge or corner, and among the faces around the
/// nearest skin vertex only: a 10⁻¹² m change of the reference moved a full-resolution T-shirt XL
/// drape by 0.3 mm on average, 1.5 mm at most, where the morph start moves it by 10⁻⁸ m).
RowMatrixX3d transfer_drape(const RowMatrixX3d& garment, const TriMesh& from, const RowMatrixX3d& to);

/// The stepper options of a continued drape's phase run with `options` (the fine relaxation's:
/// fine_relaxation_options(options)): options.sim with the drape's damping, the fabric's friction
/// and the continuation's contact (ramp, edge points, body points, the stiffer of the two rates).
SimOptions continued_stepper_options(const DrapeOptions& options, const Fabric& fabric);

/// Drapes `g` on the body whose skin is `target` by continuation from `reference` (made for `g`
/// with the same options). The continuation needs the skin only (no landmarks: nothing is placed).
/// Throws Error when the reference does not fit the garment (vertex count) or the body (topology).
DrapeResult drape_from(const Garment& g, const DrapeReference& reference, const TriMesh& target,
                       const DrapeOptions& options = {},
                       const std::function<void(const char*, const ClothStepper&)>& frame = {});

}  // namespace vfit::sim
