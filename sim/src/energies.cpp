#include "vfit/sim/energies.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace vfit::sim {

double spring_energy(const Eigen::Vector3d& xi, const Eigen::Vector3d& xj, double rest, double k, double k2,
                     double limit, double compression, double jamming) {
  const double l = (xi - xj).norm();
  const double s = l - rest, s2 = std::max(0.0, l - (1 + limit) * rest);
  const double kk = s < 0 ? compression * k : k;
  const double s3 = std::min(0.0, l - (1 - jamming) * rest);  // beyond the jamming strain
  return 0.5 * kk * s * s + (k2 > 0 ? 0.5 * k2 * s2 * s2 : 0.0) + 0.5 * (1 - compression) * k * s3 * s3;
}

Vector6d spring_gradient(const Eigen::Vector3d& xi, const Eigen::Vector3d& xj, double rest, double k, double k2,
                         double limit, double compression, double jamming) {
  const Eigen::Vector3d d = xi - xj;
  const double l = d.norm();
  Eigen::Vector3d gi = Eigen::Vector3d::Zero();
  if (rest == 0.0) {
    gi = k * d;  // zero rest length: well defined at l = 0
  } else if (l > 0) {
    const double s2 = std::max(0.0, l - (1 + limit) * rest);
    const double kk = l < rest ? compression * k : k;
    const double s3 = std::min(0.0, l - (1 - jamming) * rest);
    gi = (kk * (l - rest) + k2 * s2 + (1 - compression) * k * s3) / l * d;
  }
  Vector6d g;
  g << gi, -gi;
  return g;
}

Eigen::Matrix3d spring_hessian_block(const Eigen::Vector3d& xi, const Eigen::Vector3d& xj, double rest, double k,
                                     bool project, double k2, double limit, double compression, bool bound_compression,
                                     double jamming) {
  const Eigen::Vector3d d = xi - xj;
  const double l = d.norm();
  if (rest == 0.0 || l == 0.0) return k * Eigen::Matrix3d::Identity();
  // Beyond the jamming strain the tensile stiffness is back: (1 − compression)·k on top.
  const double L3 = (1 - jamming) * rest, k3 = l < L3 ? (1 - compression) * k : 0.0;
  // The force of a compressed spring is compression·k·(l − L) (kf); with bound_compression its
  // axial stiffness is the tensile k at the rest length, blending (smoothstep) down to the true
  // compression·k at compression_bound_strain and beyond: an upper bound (energies.hpp).
  const double kf = l < rest ? compression * k : k;
  if (l < rest) {
    double share = 0;
    if (bound_compression) {
      const double u = std::min(1.0, (rest - l) / (compression_bound_strain * rest));
      share = 1 - u * u * (3 - 2 * u);
    }
    k *= compression + (1 - compression) * share;
  }
  const Eigen::Vector3d u = d / l;
  const Eigen::Matrix3d uu = u * u.transpose();
  const double L2 = (1 + limit) * rest;
  const bool stiff = k2 > 0 && l > L2;
  double axial = k + (stiff ? k2 : 0.0) + k3;
  double transverse = kf * (1.0 - rest / l) + (stiff ? k2 * (1.0 - L2 / l) : 0.0) + k3 * (1.0 - L3 / l);
  if (project) transverse = std::max(0.0, transverse);
  return axial * uu + transverse * (Eigen::Matrix3d::Identity() - uu);
}

Matrix6d spring_hessian(const Eigen::Vector3d& xi, const Eigen::Vector3d& xj, double rest, double k, bool project,
                        double k2, double limit, double compression, double jamming) {
  const Eigen::Matrix3d H = spring_hessian_block(xi, xj, rest, k, project, k2, limit, compression, false, jamming);
  Matrix6d out;
  out << H, -H, -H, H;
  return out;
}

Eigen::Vector4d bending_weights(const Eigen::Vector3d& x0, const Eigen::Vector3d& x1, const Eigen::Vector3d& x2,
                                const Eigen::Vector3d& x3, double B) {
  // Edges as in Bergou et al. 2006: e0 = x1 − x0, e1 = x2 − x0, e2 = x3 − x0, e3 = x2 − x1,
  // e4 = x3 − x1; c_ij = cot of the angle between e_i and e_j.
  const Eigen::Vector3d e0 = x1 - x0, e1 = x2 - x0, e2 = x3 - x0, e3 = x2 - x1, e4 = x3 - x1;
  auto cot = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return a.dot(b) / std::max(a.cross(b).norm(), 1e-300);
  };
  const double c01 = cot(e0, e1), c02 = cot(e0, e2), c03 = cot(-e0, e3), c04 = cot(-e0, e4);
  const double A0 = 0.5 * e0.cross(e1).norm(), A1 = 0.5 * e0.cross(e2).norm();
  Eigen::Vector4d K(c03 + c04, c01 + c02, -c01 - c03, -c02 - c04);
  return K * std::sqrt(B / bending_calibration * 3.0 / (A0 + A1));
}

double bending_energy(const Eigen::Matrix<double, 4, 3>& X, const Eigen::Vector4d& K) {
  return 0.5 * (K.transpose() * X).squaredNorm();
}

Vector12d bending_gradient(const Eigen::Matrix<double, 4, 3>& X, const Eigen::Vector4d& K) {
  const Eigen::RowVector3d s = K.transpose() * X;
  Vector12d g;
  for (int i = 0; i < 4; ++i) g.segment<3>(3 * i) = K(i) * s.transpose();
  return g;
}

Matrix12d bending_hessian(const Eigen::Vector4d& K) {
  Matrix12d H;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) H.block<3, 3>(3 * i, 3 * j) = K(i) * K(j) * Eigen::Matrix3d::Identity();
  return H;
}

namespace {
/// The penalty as a function of the depth p = t − n·(x − c) into the contact band, and its
/// first two derivatives: cubic on [0, w] (stiffness ramps from 0 to k), quadratic beyond.
struct Ramp {
  double e, de, dde;
};
Ramp ramp(double p, double k, double w) {
  if (p <= 0) return {0, 0, 0};
  if (w <= 0) return {0.5 * k * p * p, k * p, k};
  if (p < w) return {k * p * p * p / (6 * w), 0.5 * k * p * p / w, k * p / w};
  return {k * (0.5 * p * p - 0.5 * w * p + w * w / 6), k * (p - 0.5 * w), k};
}
}  // namespace

double contact_penalty(double depth, double k, double w) { return ramp(depth, k, w).e; }
double contact_force(double depth, double k, double w) { return ramp(depth, k, w).de; }
double contact_stiffness(double depth, double k, double w) { return ramp(depth, k, w).dde; }

double contact_energy(const Eigen::Vector3d& x, const Eigen::Vector3d& n, const Eigen::Vector3d& c, double t, double k,
                      double w) {
  return ramp(t - n.dot(x - c), k, w).e;
}

Eigen::Vector3d contact_gradient(const Eigen::Vector3d& x, const Eigen::Vector3d& n, const Eigen::Vector3d& c, double t,
                                 double k, double w) {
  return -ramp(t - n.dot(x - c), k, w).de * n;
}

Eigen::Matrix3d contact_hessian(const Eigen::Vector3d& x, const Eigen::Vector3d& n, const Eigen::Vector3d& c, double t,
                                double k, double w) {
  return ramp(t - n.dot(x - c), k, w).dde * n * n.transpose();
}

double self_contact_energy(const Eigen::Matrix<double, 4, 3>& X, const Eigen::Vector4d& c, const Eigen::Vector3d& n, double t,
                           double k, double ramp_width) {
  return contact_energy((c.transpose() * X).transpose(), n, Eigen::Vector3d::Zero(), t, k, ramp_width);
}

Vector12d self_contact_gradient(const Eigen::Matrix<double, 4, 3>& X, const Eigen::Vector4d& c, const Eigen::Vector3d& n, double t,
                                double k, double ramp_width) {
  const Eigen::Vector3d gr = contact_gradient((c.transpose() * X).transpose(), n, Eigen::Vector3d::Zero(), t, k, ramp_width);
  Vector12d g;
  for (int a = 0; a < 4; ++a) g.segment<3>(3 * a) = c(a) * gr;
  return g;
}

Matrix12d self_contact_hessian(const Eigen::Matrix<double, 4, 3>& X, const Eigen::Vector4d& c, const Eigen::Vector3d& n, double t,
                               double k, double ramp_width) {
  const Eigen::Matrix3d Hr = contact_hessian((c.transpose() * X).transpose(), n, Eigen::Vector3d::Zero(), t, k, ramp_width);
  Matrix12d H;
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) H.block<3, 3>(3 * a, 3 * b) = c(a) * c(b) * Hr;
  return H;
}

}  // namespace vfit::sim
