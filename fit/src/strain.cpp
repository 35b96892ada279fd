#include "vfit/fit/strain.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace vfit::fit {

FaceStrain face_strain(const RowMatrixX3d& X, const RowMatrixX3i& F, const GarmentRest& rest) {
  const Eigen::Index nf = F.rows();
  FaceStrain s;
  s.warp.resize(nf);
  s.weft.resize(nf);
  s.shear.resize(nf);
  s.area.resize(nf);
  s.tension.resize(nf);
  for (Eigen::Index f = 0; f < nf; ++f) {
    Eigen::Matrix2d Dm;
    Dm << rest.rest(f, 0), rest.rest(f, 2), rest.rest(f, 1), rest.rest(f, 3);
    Eigen::Matrix<double, 3, 2> Ds;
    Ds.col(0) = (X.row(F(f, 1)) - X.row(F(f, 0))).transpose();
    Ds.col(1) = (X.row(F(f, 2)) - X.row(F(f, 0))).transpose();
    const Eigen::Matrix<double, 3, 2> Fd = Ds * Dm.inverse();
    const Eigen::Vector3d a = Fd.col(0), b = Fd.col(1);
    const double la = a.norm(), lb = b.norm();
    s.warp[f] = la - 1;
    s.weft[f] = lb - 1;
    const Eigen::Vector3d ah = a / std::max(la, 1e-12), bh = b / std::max(lb, 1e-12);
    s.shear[f] = M_PI / 2 - std::acos(std::clamp(ah.dot(bh), -1.0, 1.0));
    s.area[f] = 0.5 * Ds.col(0).cross(Ds.col(1)).norm();
    const double Tu = rest.stretch_warp * std::max(s.warp[f], 0.0), Tv = rest.stretch_weft * std::max(s.weft[f], 0.0);
    const double tau = rest.shear * s.shear[f];
    s.tension[f] = Tu * ah * ah.transpose() + Tv * bh * bh.transpose() + tau * (ah * bh.transpose() + bh * ah.transpose());
  }
  return s;
}

Eigen::VectorXd to_vertices(const RowMatrixX3i& F, int nv, const Eigen::VectorXd& fv, const Eigen::VectorXd& area) {
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(nv), w = Eigen::VectorXd::Zero(nv);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      sum[F(f, k)] += area[f] * fv[f];
      w[F(f, k)] += area[f];
    }
  for (int i = 0; i < nv; ++i) sum[i] = w[i] > 0 ? sum[i] / w[i] : 0.0;
  return sum;
}

}  // namespace vfit::fit
