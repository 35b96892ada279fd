#pragma once
/// \file placement.hpp
/// Initial 3D placement of the panels around a body before sewing (after delfem2 / GarmentCode:
/// panels wrapped on cylinders clear of the body, then sewn shut).
///
/// The placement is data: each panel's `Placement` (patterns/pattern.hpp) names a strategy by its
/// `wrap` and where it goes by its `region` and `top`; the strategies know the body only as a
/// `BodyShape` (skin + named landmarks, core/body_shape.hpp), and every constant they use is in
/// `PlacementOptions` with its unit. A new garment (a skirt, a jacket) is a new pattern, not new
/// simulator code.
///
/// Strategies:
/// - **torso wrap** (wrap cylinder_front / cylinder_back): wrapped on an elliptic cylinder around
///   the vertical torso axis through the body's mid-plane (between the shoulder landmarks: a body
///   shifted in x, y or z gets the same placement, shifted), semi-axes the torso's half-width and
///   half-depth plus `clearance`, in front of / behind the body; horizontal material distance maps
///   to arc length, and the ellipse grows where a panel is wider than its quarter. The panel top
///   (its highest point) goes to the placement's `top` landmark height + `top_offset`, or, with no
///   `top`, above the shoulders (the highest skin beside the neck).
/// - **limb tube** (wrap cylinder_arm): wrapped on a cylinder around a limb's axis (the two
///   landmarks `LimbTubeOptions::axes` gives for the region, e.g. shoulder_l → elbow_l), radius so
///   that the panel covers `cover` of the circumference (at least the limb radius plus the
///   clearance); the panel top at the first landmark.
/// - **flat** (wrap flat): the panel as drawn, in a vertical plane facing +z, `clearance` in front
///   of the torso, its centre line on the body's mid-plane, its top as for the torso wrap.
#include "vfit/core/body_shape.hpp"
#include "vfit/sim/garment.hpp"

#include <array>
#include <map>
#include <string>

namespace vfit::sim {

/// Constants of the torso wrap; the defaults are those every shipped drape was made with.
struct TorsoWrapOptions {
  double below_hips = 0.10;        ///< m, the torso extents are measured from this far below the hip joints to the neck
  double neck_half_width = 0.09;   ///< m, skin closer than this to the mid-plane is the neck/head, not a shoulder
  double shoulder_reach = 0.15;    ///< m, the shoulder tops are looked for up to this far above the neck landmark
  double band = 0.01;              ///< m, height of the bands over which a panel's width is tabulated
  double max_flare = 0.3;          ///< m/m, largest change of the ellipse's semi-axis per metre of height (≈ 4 % vertical stretch)
};

/// Constants of the limb tube (measured on the shipped sleeves: 90 % cover sews shut in 0.2–0.5 s).
struct LimbTubeOptions {
  double cover = 0.9;                ///< fraction of the tube's circumference a panel's width covers
  double radius_from = 0.3;          ///< the limb radius is the mean skin distance to the axis from this fraction of the axis…
  double radius_to = 0.8;            ///< …to this fraction
  double max_radius = 0.12;          ///< m, skin farther than this from the axis is not the limb
  double fallback_radius = 0.05;     ///< m, limb radius when no skin is found
  /// Region → the two landmarks of its axis (start at the panel top, then along the limb).
  std::map<std::string, std::array<std::string, 2>> axes = {{"arm_left", {"shoulder_l", "elbow_l"}},
                                                            {"arm_right", {"shoulder_r", "elbow_r"}}};
};

struct PlacementOptions {
  double clearance = 0.03;  ///< m, distance kept from the body (every strategy)
  TorsoWrapOptions torso;
  LimbTubeOptions limb;
};

/// The strategies, as `Placement::wrap` names them.
enum class PlacementStrategy { TorsoWrapFront, TorsoWrapBack, LimbTube, Flat };
/// The strategy `wrap` names; throws Error for an unknown wrap.
PlacementStrategy placement_strategy(const std::string& wrap);

/// #V×3 initial positions of the garment's vertices (m). Throws Error if the body lacks a
/// landmark a panel needs or a panel's region has no limb axis.
RowMatrixX3d place_garment(const Garment& garment, const BodyShape& body, const PlacementOptions& options = {});

}  // namespace vfit::sim
