#include "vfit/body/measurement_regression.hpp"

#include "vfit/body/measurements.hpp"
#include "vfit/core/error.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <random>

namespace vfit::body {

namespace {

BodyParams with_sliders(const Eigen::Matrix<double, 5, 1>& x) {
  BodyParams p;
  p.height = std::clamp(x(0), 0.0, 1.0);
  p.weight = std::clamp(x(1), 0.0, 1.0);
  p.measure_slider("bust-circ") = std::clamp(x(2), -1.0, 1.0);
  p.measure_slider("waist-circ") = std::clamp(x(3), -1.0, 1.0);
  p.measure_slider("hips-circ") = std::clamp(x(4), -1.0, 1.0);
  return p;
}

Eigen::Vector4d tape(const Measurements& m) { return {m.height, m.bust, m.waist, m.hips}; }

}  // namespace

Eigen::VectorXd MeasurementRegression::features(const Eigen::Vector4d& m) const {
  const Eigen::Vector4d z = (m - m_mean).cwiseQuotient(m_scale);
  Eigen::VectorXd f(15);
  int k = 0;
  f(k++) = 1;
  for (int i = 0; i < 4; ++i) f(k++) = z(i);
  for (int i = 0; i < 4; ++i)
    for (int j = i; j < 4; ++j) f(k++) = z(i) * z(j);
  return f;
}

Eigen::VectorXd MeasurementRegression::slider_features(const BodyParams& p) {
  const double x[5] = {p.height, p.weight, p.measure[BodyParams::measure_index("bust-circ")],
                       p.measure[BodyParams::measure_index("waist-circ")], p.measure[BodyParams::measure_index("hips-circ")]};
  Eigen::VectorXd f(21);
  int k = 0;
  f(k++) = 1;
  for (double v : x) f(k++) = v;
  for (int i = 0; i < 5; ++i)
    for (int j = i; j < 5; ++j) f(k++) = x[i] * x[j];
  return f;
}

Measurements MeasurementRegression::approximate(double height, double bust, double waist, double hips) const {
  const Eigen::VectorXd lv = (slider_features(params(height, bust, waist, hips)).transpose() * m_level_coef).transpose();
  Measurements m;
  m.height = height;
  m.bust = bust;
  m.waist = waist;
  m.hips = hips;
  m.bust_level = lv(0);
  m.underbust_level = lv(1);
  m.waist_level = lv(2);
  m.hips_level = lv(3);
  return m;
}

MeasurementRegression::MeasurementRegression(const BodyModel& model, int samples, unsigned seed) {
  if (samples < 30) throw InputError("measurement regression: needs at least 30 sample bodies");
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1), u11(-1, 1);
  std::vector<Eigen::Matrix<double, 5, 1>> X;
  std::vector<Eigen::Vector4d> M, L;  // tape values, girth levels
  for (int s = 0; s < samples; ++s) {
    Eigen::Matrix<double, 5, 1> x;
    x << u01(rng), u01(rng), u11(rng), u11(rng), u11(rng);
    try {
      const Measurements me = measure(model.build(with_sliders(x)), model);
      M.push_back(tape(me));
      L.push_back(Eigen::Vector4d(me.bust_level, me.underbust_level, me.waist_level, me.hips_level));
      X.push_back(x);
    } catch (const InputError&) {
    }
  }
  const int n = static_cast<int>(M.size());
  m_mean = Eigen::Vector4d::Zero();
  for (const auto& m : M) m_mean += m;
  m_mean /= n;
  m_scale = Eigen::Vector4d::Zero();
  for (const auto& m : M) m_scale += (m - m_mean).cwiseAbs2();
  m_scale = (m_scale / n).cwiseSqrt().cwiseMax(1e-6);
  // Fit on four fifths, measure the error on the rest, then refit on all.
  auto fit = [&](int lo, int hi, int skip_lo, int skip_hi) {
    std::vector<int> rows;
    for (int i = lo; i < hi; ++i)
      if (i < skip_lo || i >= skip_hi) rows.push_back(i);
    Eigen::MatrixXd A(rows.size(), 15), B(rows.size(), 5);
    for (size_t r = 0; r < rows.size(); ++r) {
      A.row(r) = features(M[rows[r]]).transpose();
      B.row(r) = X[rows[r]].transpose();
    }
    const Eigen::MatrixXd AtA = A.transpose() * A + 1e-6 * Eigen::MatrixXd::Identity(15, 15);
    return Eigen::MatrixXd(AtA.ldlt().solve(A.transpose() * B));
  };
  const int held = n / 5;
  m_coef = fit(0, n, n - held, n);
  std::vector<double> err;
  for (int i = n - held; i < n; ++i) {
    const Eigen::Matrix<double, 5, 1> x = (features(M[i]).transpose() * m_coef).transpose();
    const Eigen::Vector4d got = tape(measure(model.build(with_sliders(x)), model));
    for (int k = 0; k < 4; ++k) err.push_back(std::abs(got(k) - M[i](k)));
  }
  std::sort(err.begin(), err.end());
  m_error_p95 = err.empty() ? 0 : err[static_cast<size_t>(0.95 * (err.size() - 1))];
  m_coef = fit(0, n, n, n);
  // Levels from the sliders: fitted on four fifths, checked on the rest, refitted on all.
  auto fit_levels = [&](int skip_lo, int skip_hi) {
    std::vector<int> rows;
    for (int i = 0; i < n; ++i)
      if (i < skip_lo || i >= skip_hi) rows.push_back(i);
    Eigen::MatrixXd A(rows.size(), 21), B(rows.size(), 4);
    for (size_t r = 0; r < rows.size(); ++r) {
      A.row(r) = slider_features(with_sliders(X[rows[r]])).transpose();
      B.row(r) = L[rows[r]].transpose();
    }
    const Eigen::MatrixXd AtA = A.transpose() * A + 1e-8 * Eigen::MatrixXd::Identity(21, 21);
    return Eigen::MatrixXd(AtA.ldlt().solve(A.transpose() * B));
  };
  m_level_coef = fit_levels(n - held, n);
  std::vector<double> lerr;
  for (int i = n - held; i < n; ++i) {
    const Eigen::VectorXd got = (slider_features(with_sliders(X[i])).transpose() * m_level_coef).transpose();
    for (int k = 0; k < 4; ++k) lerr.push_back(std::abs(got(k) - L[i](k)));
  }
  std::sort(lerr.begin(), lerr.end());
  m_level_error_p95 = lerr.empty() ? 0 : lerr[static_cast<size_t>(0.95 * (lerr.size() - 1))];
  m_level_coef = fit_levels(n, n);
}

BodyParams MeasurementRegression::params(double height, double bust, double waist, double hips) const {
  FitTargets t{height, bust, waist, hips};
  check_plausible(t);
  const Eigen::Matrix<double, 5, 1> x = (features(Eigen::Vector4d(height, bust, waist, hips)).transpose() * m_coef).transpose();
  return with_sliders(x);
}

}  // namespace vfit::body
