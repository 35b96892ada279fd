#include "vfit/body/body_fit.hpp"

#include "vfit/core/error.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <sstream>

namespace vfit::body {

namespace {

struct Var {
  const char* name;
  double lo, hi, reg;  // bounds and Tikhonov weight (cm of residual per slider unit)
};
// Order: height, weight, bust-circ, waist-circ, hips-circ.
constexpr Var kVars[] = {{"height", 0, 1, 0.0}, {"weight", 0, 1, 0.5},
                         {"bust-circ", -1, 1, 1.0}, {"waist-circ", -1, 1, 1.0}, {"hips-circ", -1, 1, 1.0}};
constexpr int kN = 5;

BodyParams apply(BodyParams p, const Eigen::Matrix<double, kN, 1>& x) {
  p.height = x(0);
  p.weight = x(1);
  p.measure_slider("bust-circ") = x(2);
  p.measure_slider("waist-circ") = x(3);
  p.measure_slider("hips-circ") = x(4);
  return p;
}

struct Plausible {
  const char* name;
  double lo, hi;  // m
};
constexpr Plausible kHeight{"height", 1.35, 2.05}, kBust{"bust", 0.65, 1.30}, kWaist{"waist", 0.50, 1.20},
    kHips{"hips", 0.72, 1.40};

}  // namespace

namespace {
std::vector<std::pair<Plausible, double>> requested(const FitTargets& t) {
  std::vector<std::pair<Plausible, double>> req;
  if (t.height) req.push_back({kHeight, *t.height});
  if (t.bust) req.push_back({kBust, *t.bust});
  if (t.waist) req.push_back({kWaist, *t.waist});
  if (t.hips) req.push_back({kHips, *t.hips});
  return req;
}
}  // namespace

void check_plausible(const FitTargets& t) {
  const auto req = requested(t);
  if (req.empty()) throw InputError("body fit: give at least one measurement (height, bust, waist, hips)");
  for (const auto& [range, v] : req)
    if (!std::isfinite(v) || v < range.lo || v > range.hi) {
      std::ostringstream msg;
      msg << "body fit: requested " << range.name << " " << v * 100 << " cm is outside the model's range ["
          << range.lo * 100 << ", " << range.hi * 100 << "] cm";
      throw InputError(msg.str());
    }
}

FitResult fit_body(const FitTargets& t, const FitOptions& opt, const BodyModel& model) {
  check_plausible(t);
  const auto req = requested(t);
  auto value = [&](const Measurements& m, const Plausible& r) {
    return r.name == kHeight.name ? m.height : r.name == kBust.name ? m.bust : r.name == kWaist.name ? m.waist : m.hips;
  };
  const int nr = static_cast<int>(req.size());
  Eigen::Matrix<double, kN, 1> x0;
  x0 << opt.start.height, opt.start.weight, opt.start.measure[BodyParams::measure_index("bust-circ")],
      opt.start.measure[BodyParams::measure_index("waist-circ")], opt.start.measure[BodyParams::measure_index("hips-circ")];
  const Eigen::Matrix<double, kN, 1> prior = x0;
  // Residual vector in cm: measurement misfits, then regularisation rows.
  auto residual = [&](const Eigen::Matrix<double, kN, 1>& x, Measurements* out) {
    const Measurements m = measure(model.build(apply(opt.start, x)), model);
    if (out) *out = m;
    Eigen::VectorXd r(nr + kN);
    for (int i = 0; i < nr; ++i) r(i) = 100.0 * (value(m, req[i].first) - req[i].second);
    for (int k = 0; k < kN; ++k) r(nr + k) = kVars[k].reg * (x(k) - (k == 1 ? prior(1) : k == 0 ? prior(0) : 0.0));
    return r;
  };
  auto clamp = [](Eigen::Matrix<double, kN, 1> x) {
    for (int k = 0; k < kN; ++k) x(k) = std::clamp(x(k), kVars[k].lo, kVars[k].hi);
    return x;
  };
  Eigen::Matrix<double, kN, 1> x = x0;
  Measurements m;
  Eigen::VectorXd r = residual(x, &m);
  double lambda = 1e-2;
  FitResult result;
  int it = 0;
  auto misfit = [&](const Eigen::VectorXd& rr) { return rr.head(nr).cwiseAbs().maxCoeff(); };
  for (; it < opt.max_iterations && misfit(r) > 0.25 * opt.tolerance * 100; ++it) {
    Eigen::Matrix<double, Eigen::Dynamic, kN> J(nr + kN, kN);
    for (int k = 0; k < kN; ++k) {
      Eigen::Matrix<double, kN, 1> xp = x;
      const double h = xp(k) + 0.02 <= kVars[k].hi ? 0.02 : -0.02;
      xp(k) += h;
      J.col(k) = (residual(xp, nullptr) - r) / h;
    }
    bool improved = false;
    for (int tries = 0; tries < 6 && !improved; ++tries) {
      Eigen::Matrix<double, kN, kN> A = J.transpose() * J;
      A.diagonal() += lambda * (A.diagonal().array() + 1e-3).matrix();
      const Eigen::Matrix<double, kN, 1> step = -A.ldlt().solve(J.transpose() * r);
      const Eigen::Matrix<double, kN, 1> xn = clamp(x + step);
      Measurements mn;
      const Eigen::VectorXd rn = residual(xn, &mn);
      if (rn.squaredNorm() < r.squaredNorm()) {
        x = xn;
        r = rn;
        m = mn;
        lambda = std::max(lambda / 3, 1e-6);
        improved = true;
      } else {
        lambda *= 4;
      }
    }
    if (!improved) break;
  }
  result.params = apply(opt.start, x);
  result.body = model.build(result.params);
  result.achieved = m;
  result.iterations = it;
  result.max_residual = misfit(r) / 100.0;
  if (result.max_residual > opt.tolerance) {
    std::ostringstream msg;
    msg << "body fit: the model cannot reach the requested measurements within " << opt.tolerance * 100
        << " cm (outside the model's range):";
    for (const auto& [range, v] : req)
      msg << " " << range.name << " requested " << v * 100 << " cm, reached " << value(m, range) * 100 << " cm;";
    throw InputError(msg.str());
  }
  return result;
}

}  // namespace vfit::body
