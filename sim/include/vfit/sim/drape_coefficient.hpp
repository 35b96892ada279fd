#pragma once
/// \file drape_coefficient.hpp
/// The measures of the Cusick drape test (Cusick 1968, "The measurement of fabric drape", J. Text.
/// Inst. 59; standardised as BS 5058 and ISO 9073-9): a circular specimen lies concentric on a
/// smaller support disc and hangs in folds under its own weight; the drape coefficient is the
/// share of the unsupported annulus that its vertical shadow covers,
///
///     DC = (A_shadow − A_support) / (A_specimen − A_support),
///
/// from 0 (hangs straight down) to 1 (stays flat), and the *nodes* are its folds, counted round
/// the rim. Here the shadow is the union of the cloth's triangles projected along gravity (−y) on
/// the x–z plane, rasterised on a grid; the scenes are `sim/scenes/cusick_*.json`.
#include "vfit/core/mesh.hpp"

namespace vfit::sim {

/// Area (m²) of the vertical shadow of `mesh` (its triangles projected along y onto x–z), as the
/// cells of a `resolution`-metre grid over [−half_extent, half_extent]² whose centres some
/// triangle covers. Throws Error for a non-positive resolution or extent.
double shadow_area(const TriMesh& mesh, double resolution = 0.001, double half_extent = 0.2);

/// DC of a draped specimen of radius `specimen_radius` (m) on a support of radius
/// `support_radius`, centred on x = z = 0 (ISO 9073-9: 30 cm specimen, 18 cm support).
double drape_coefficient(const TriMesh& mesh, double support_radius = 0.09, double specimen_radius = 0.15);

/// The folds (nodes) of a draped specimen centred on x = z = 0: the outermost horizontal radius
/// of the cloth in each of 360 one-degree sectors (vertices and edge points every 2 mm), smoothed
/// over ±5°, and its local maxima that rise at least `prominence` (m) above the lower of the
/// minima on either side. A flat or uniformly hanging specimen has none.
int drape_nodes(const TriMesh& mesh, double prominence = 0.005);

}  // namespace vfit::sim
