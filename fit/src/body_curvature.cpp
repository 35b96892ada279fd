#include "vfit/fit/body_curvature.hpp"

#include <CGAL/Eigen_matrix.h>
#include <CGAL/Eigen_vector.h>
#include <CGAL/Monge_via_jet_fitting.h>
#include <CGAL/Simple_cartesian.h>
#include <Eigen/QR>

#include <algorithm>
#include <limits>

namespace vfit::fit {

namespace {
using K = CGAL::Simple_cartesian<double>;

/// CGAL's SvdTraits for the jet's least-squares fit, by Eigen's column-pivoting Householder QR
/// instead of CGAL's default Jacobi SVD (Eigen_svd): the same least-squares solution of the
/// small full-rank system (a 2-ring's 10–20 points, 6 unknowns), at a fraction of the cost (the
/// SVD was 30 % of a fit report's measures). The condition number returned, which the Monge form
/// only stores, is estimated from R's diagonal.
struct QrLeastSquares {
  using FT = double;
  using Vector = CGAL::Eigen_vector<FT>;
  using Matrix = CGAL::Eigen_matrix<FT>;
  static FT solve(const Matrix& M, Vector& B) {
    const Eigen::ColPivHouseholderQR<Matrix::EigenType> qr(M.eigen_object());
    B.eigen_object() = qr.solve(Vector::EigenType(B.eigen_object()));
    const auto d = qr.matrixR().diagonal().cwiseAbs();
    return d.minCoeff() > 0 ? d.maxCoeff() / d.minCoeff() : std::numeric_limits<FT>::infinity();
  }
};

using Monge = CGAL::Monge_via_jet_fitting<K, K, QrLeastSquares>;
}  // namespace

Eigen::Matrix3d curvature_tensor(const RowMatrixX3d& V, const RowMatrixX3d& N, const std::vector<std::vector<int>>& adj,
                                 int v) {
  std::vector<int> ring = {v};
  for (int u : adj[v]) ring.push_back(u);
  const size_t one = ring.size();
  for (size_t i = 1; i < one; ++i)
    for (int w : adj[ring[i]]) ring.push_back(w);
  std::sort(ring.begin() + 1, ring.end());
  ring.erase(std::unique(ring.begin() + 1, ring.end()), ring.end());
  ring.erase(std::remove(ring.begin() + 1, ring.end(), v), ring.end());
  if (ring.size() < 6) return Eigen::Matrix3d::Zero();
  std::vector<K::Point_3> pts;
  pts.reserve(ring.size());
  for (int i : ring) pts.emplace_back(V(i, 0), V(i, 1), V(i, 2));
  Monge fit;
  Monge::Monge_form m = fit(pts.begin(), pts.end(), 2, 2);
  m.comply_wrt_given_normal(K::Vector_3(N(v, 0), N(v, 1), N(v, 2)));
  const K::Vector_3 d1 = m.maximal_principal_direction(), d2 = m.minimal_principal_direction();
  const Eigen::Vector3d e1(d1.x(), d1.y(), d1.z()), e2(d2.x(), d2.y(), d2.z());
  return -(m.principal_curvatures(0) * e1 * e1.transpose() + m.principal_curvatures(1) * e2 * e2.transpose());
}

}  // namespace vfit::fit
