#pragma once
/// \file measurements.hpp
/// Body measurements taken as a tape measure takes them (ISO 8559-1 definitions, simplified to
/// horizontal sections of the A-posed mesh). All values in metres.
///
/// - height: top of the head to the floor.
/// - bust: horizontal girth at the bust point (the most forward torso point in the 15 cm below the
///   armpit level, where both arms first separate from the torso), over the convex hull — the
///   tape bridges the hollow between the breasts.
/// - underbust: closed horizontal girth at the inframammary fold: the lowest point of the breast
///   region (the vertices the breast-size target moves), at least 2 cm below the bust level.
/// - waist: the smallest closed horizontal girth between the hips and the underbust.
/// - hips: horizontal girth at the level of greatest buttock prominence (the most backward point
///   between 4 cm above the crotch and 12 cm above the hip joints), over the convex hull — the tape
///   bridges the cleft between the buttocks.
/// - shoulder_width: straight distance between the left and right shoulder points (the skin
///   above each shoulder joint).
/// - arm_length: shoulder point → elbow joint → wrist joint.
/// - inseam: crotch to floor.
/// Waist and hip sections exclude the arms below the elbows (body-part labels of the model), so a
/// hand touching a hip never joins the hip section.
#include "vfit/body/body_model.hpp"

#include <nlohmann/json.hpp>

namespace vfit::body {

struct Measurements {
  double height = 0;          ///< m
  double bust = 0;            ///< m
  double underbust = 0;       ///< m
  double waist = 0;           ///< m
  double hips = 0;            ///< m
  double shoulder_width = 0;  ///< m
  double arm_length = 0;      ///< m
  double inseam = 0;          ///< m
  // Levels (height above the floor, m) where the girths were taken, for drawing and checks.
  double bust_level = 0, underbust_level = 0, waist_level = 0, hips_level = 0;
};

/// Measures a body built by `model` (needs its joints). Throws InputError when a landmark cannot
/// be found (e.g. a body that is not a vfit body).
Measurements measure(const Body& body, const BodyModel& model = BodyModel::shipped());

/// Measurements in centimetres, as a size chart lists them.
nlohmann::json to_json_cm(const Measurements& m);

}  // namespace vfit::body
