#pragma once
/// \file untangle.hpp
/// History-free removal of a cloth's self-intersections, in rounds; each round searches the
/// intersecting triangle pairs anew (self_intersections.hpp; after the first, among the faces near
/// the last round's pairs) and makes one of two kinds of move.
///
/// Regions, after the global intersection analysis of Baraff, Witkin & Kass 2003, "Untangling
/// cloth" (SIGGRAPH), section 3: the mesh edges that pierce a triangle of the same cloth (CGAL's
/// exact segment–triangle test on each pair) cut the mesh along the intersection contours, and a
/// flood fill over the uncut edges splits it into regions. The largest is the cloth on its right
/// side; a small one closed off by cut edges is cloth on the wrong side of the layer it pierced.
/// A closed contour closes off a region on both layers (the pushed-through cap and the patch of
/// the other layer around it): the one that stands out more from the plane of its rim is moved,
/// the other left. Where Baraff et al. reverse the cloth–cloth repulsion of the region and let the
/// dynamics pull it back, this moves each of its vertices directly to `thickness` on the legal
/// side (the side the cut edges' outer ends are on) of the nearest triangle the region pierces,
/// along that triangle's normal.
///
/// Contours, after Volino & Magnenat-Thalmann 2006, "Resolving surface collisions through
/// intersection contour minimization": where no region is closed off — a contour from one edge
/// of the cloth to another (an armhole through the layer beside it), two slotted layers — the
/// contour is the polyline through each pair's two piercing points, and the gradient of its length
/// (central differences of the piercing points in the pair's six vertices) moves the vertices the
/// way that shortens it, the fastest by contour_step; a round that removes no pair doubles the
/// next one's step (a deep tangle), up to contour_step_growth × contour_step.
///
/// With a body, no move takes a vertex into it (UntangleOptions::body_clearance). What a round
/// limit leaves (a contour around a sleeve, layers pinched between body parts) stays counted.
#include "vfit/core/mesh.hpp"
#include "vfit/sim/collider.hpp"

namespace vfit::sim {

struct UntangleOptions {
  double thickness = 0.002;      ///< m, how far past the pierced layer a moved vertex is put
  /// Searches for intersections (after the first, local ones near the last round's pairs). At 60
  /// (until stop 41) three full-resolution dress S drapes of the full reproduction stopped with
  /// 5–9 pairs left; 300 parts them (out/table1-full-s41: 0 pairs in every accepted drape).
  int max_rounds = 300;
  double max_region_share = 0.05;  ///< regions with more of the cloth's vertices than this are left alone
  double max_move = 0.03;        ///< m, the largest move of one vertex in one round
  double contour_step = 0.001;   ///< m, the largest move of a contour-shrinking round
  double contour_step_growth = 8;  ///< a round that removes no pair doubles the next step, up to this × contour_step
  /// m: with a body, a vertex is not moved closer to it than this (unless it moves away), nor so
  /// that one of its edges newly passes through it
  double body_clearance = 0.001;
};

struct UntangleResult {
  int pairs_before = 0;   ///< self-intersecting triangle pairs (self_intersections.hpp) before
  int pairs_after = 0;    ///< and after
  int rounds = 0;         ///< intersection searches that found pairs
  int moved_vertices = 0; ///< distinct vertices moved
  double max_move = 0;    ///< m, the largest total displacement of a vertex
  double mean_move = 0;   ///< m, the mean total displacement of the moved vertices
};

/// Moves the vertices of X (faces F, a welded cloth: one vertex per seam point) that lie on the
/// wrong side of the cloth's own layers, as above, until no triangle pair crosses, no region can
/// be moved, or max_rounds. With a `body`, a move that would take a vertex within
/// body_clearance of it (closer than it was) or one of its edges through it is not made: where
/// the layers are pinched between body parts the crossing stays. Deterministic.
UntangleResult untangle(RowMatrixX3d& X, const RowMatrixX3i& F, const UntangleOptions& options = {},
                        const MeshCollider* body = nullptr);

}  // namespace vfit::sim
