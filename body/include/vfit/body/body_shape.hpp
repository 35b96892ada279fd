#pragma once
/// \file body_shape.hpp
/// A vfit body as the simulator takes it (`vfit::BodyShape`, core/body_shape.hpp): the skin and
/// the landmark vocabulary, from MakeHuman's joint helpers and the tape-measure levels. This is
/// the one place where MakeHuman's joint names meet the simulator's landmark names.
#include "vfit/body/body_model.hpp"
#include "vfit/core/body_shape.hpp"

namespace vfit::body {

/// The skin and landmarks of `body` (built by `model`): neck ← joint "neck", shoulder_l/r ←
/// "l-/r-shoulder", elbow_l/r ← "l-/r-elbow", hip_l/r ← "l-/r-upper-leg", knee_l/r ← "l-/r-knee";
/// waist and hips at the measured levels (`measure`), on the vertical through the midpoint of the
/// hip joints. Throws Error when the body lacks one of these joints.
BodyShape body_shape(const Body& body, const BodyModel& model = BodyModel::shipped());

}  // namespace vfit::body
