#pragma once
/// \file measurement_regression.hpp
/// A body from measurements in about a millisecond, for interactive use (the fitting page):
/// the sliders that body_fit.hpp fits (height, weight, bust-, waist- and hips-circumference)
/// predicted from (height, bust, waist, hips) by a quadratic least-squares regression fitted once
/// on bodies with random sliders. fit_body() (Levenberg–Marquardt, about 0.3 s) meets the
/// measurements within 5 mm; this meets them within the regression's error, which the fit
/// reports (and a caller measures the body it builds when it needs the exact values).
#include "vfit/body/body_fit.hpp"
#include "vfit/body/body_model.hpp"
#include "vfit/body/measurements.hpp"

#include <Eigen/Core>

namespace vfit::body {

class MeasurementRegression {
public:
  /// Builds and measures `samples` bodies with uniformly random sliders (seed `seed`), then fits
  /// the regression; a few seconds for 200 samples.
  explicit MeasurementRegression(const BodyModel& model = BodyModel::shipped(), int samples = 200, unsigned seed = 1);
  /// The sliders for the measurements (m; all four required), clamped to their ranges. Throws
  /// InputError for a measurement outside the model's plausible range (as fit_body does).
  BodyParams params(double height, double bust, double waist, double hips) const;
  /// Held-out error of the measurements the predicted sliders give, m: 95th percentile over the
  /// four measurements and a fifth of the samples kept out of the fit.
  double error_p95() const { return m_error_p95; }
  /// The measurements of the body built from params(height, bust, waist, hips) without measuring
  /// it: the requested girths and height, and the girth levels (where the fit regions are) by a
  /// second quadratic regression on the sliders (held-out error in level_error_p95()).
  Measurements approximate(double height, double bust, double waist, double hips) const;
  double level_error_p95() const { return m_level_error_p95; }

private:
  Eigen::MatrixXd m_coef;  ///< 15 features × 5 sliders
  Eigen::MatrixXd m_level_coef;  ///< 21 slider features × 4 levels (bust, underbust, waist, hips)
  double m_level_error_p95 = 0;
  static Eigen::VectorXd slider_features(const BodyParams& p);
  Eigen::VectorXd m_mean, m_scale;  ///< of the four measurements, for the features
  double m_error_p95 = 0;
  Eigen::VectorXd features(const Eigen::Vector4d& m) const;
};

}  // namespace vfit::body
