#pragma once
/// \file body_fit.hpp
/// A body from a shopper's measurements: fits the model's sliders so that the tape-measure
/// values of `measure()` match the requested ones.
///
/// Method: projected Levenberg–Marquardt over five sliders (height, weight, and the bust-,
/// waist- and hips-circumference measurement sliders), residuals in centimetres, a forward-
/// difference Jacobian, and a weak Tikhonov term that keeps the measurement sliders near 0 when
/// the targets leave freedom. Sliders stay inside their MakeHuman ranges, so a request the model
/// cannot reach is refused rather than extrapolated.
#include "vfit/body/body_model.hpp"
#include "vfit/body/measurements.hpp"

#include <optional>

namespace vfit::body {

/// Requested measurements, metres; at least one must be set.
struct FitTargets {
  std::optional<double> height, bust, waist, hips;
};

struct FitOptions {
  double tolerance = 0.005;  ///< m: every requested value must be met within this
  int max_iterations = 30;
  BodyParams start;          ///< other sliders (age, muscle, ethnic mix…) are kept from here
};

struct FitResult {
  BodyParams params;
  Body body;
  Measurements achieved;
  double max_residual = 0;  ///< m, over the requested measurements
  int iterations = 0;
};

/// Throws InputError naming the measurement when a request is not finite or outside the
/// documented plausible ranges (height 135–205, bust 65–130, waist 50–120, hips 72–140 cm), or empty.
void check_plausible(const FitTargets& targets);

/// Throws InputError when a request is outside the model's range (checked first against the
/// documented plausible ranges, then by the residual after fitting), naming the measurement.
FitResult fit_body(const FitTargets& targets, const FitOptions& options = {},
                   const BodyModel& model = BodyModel::shipped());

}  // namespace vfit::body
