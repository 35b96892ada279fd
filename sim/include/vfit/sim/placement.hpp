#pragma once
/// \file placement.hpp
/// Initial 3D placement of the panels around a body, from each panel's placement hint and the
/// body's joints (after delfem2 / GarmentCode: panels wrapped on cylinders clear of the body,
/// then sewn).
///
/// The panel's `wrap` picks the strategy, its `region` where it goes (they must agree):
/// - torso_front / torso_back (wrap cylinder_front / cylinder_back): wrapped on an elliptic
///   cylinder around the vertical torso axis through the body's mid-plane (between the
///   shoulder joints: a body shifted in x, y or z gets the same placement, shifted)
///   (semi-axes: the torso's half-width and half-depth plus `clearance`), in front of / behind
///   the body; the panel top (its highest point) at the neck joint height.
/// - arm_left / arm_right (wrap cylinder_arm): wrapped on a cylinder around the upper arm (shoulder → elbow joint),
///   radius so that the panel covers 90 % of the circumference (at least the arm radius plus the
///   clearance); the sleeve-cap top at the shoulder joint.
#include "vfit/body/body_model.hpp"
#include "vfit/sim/garment.hpp"

namespace vfit::sim {

struct PlacementOptions {
  double clearance = 0.03;  ///< m, distance kept from the body
};

/// #V×3 initial positions of the garment's vertices (m). Throws Error if the body lacks a
/// needed joint.
RowMatrixX3d place_garment(const Garment& garment, const body::Body& body, const PlacementOptions& options = {});

}  // namespace vfit::sim
