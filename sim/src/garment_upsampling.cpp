#include "vfit/sim/garment_upsampling.hpp"

#include "vfit/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vfit::sim {

Eigen::SparseMatrix<double> upsampling_matrix(const Garment& c, const Garment& f) {
  if (c.pattern.panels.size() != f.pattern.panels.size())
    throw InputError("upsample: the garments have different panels (" + std::to_string(c.pattern.panels.size()) + " vs " +
                     std::to_string(f.pattern.panels.size()) + ")");
  const int panels = static_cast<int>(c.pattern.panels.size());
  std::vector<std::vector<int>> tris(panels);
  for (int t = 0; t < c.faces.rows(); ++t) tris[c.panel_of[c.faces(t, 0)]].push_back(t);
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(3 * f.rest.rows());
  for (int i = 0; i < f.rest.rows(); ++i) {
    const Eigen::Vector2d p = f.rest.row(i).head<2>().transpose();
    double best = -std::numeric_limits<double>::infinity();
    int bt = -1;
    Eigen::Vector3d bw;
    for (int t : tris[f.panel_of[i]]) {
      const Eigen::Vector2d a = c.rest.row(c.faces(t, 0)).head<2>(), b = c.rest.row(c.faces(t, 1)).head<2>(),
                            d = c.rest.row(c.faces(t, 2)).head<2>();
      const double det = (b - a).x() * (d - a).y() - (b - a).y() * (d - a).x();
      if (std::abs(det) < 1e-18) continue;
      const double w1 = ((p - a).x() * (d - a).y() - (p - a).y() * (d - a).x()) / det;
      const double w2 = ((b - a).x() * (p - a).y() - (b - a).y() * (p - a).x()) / det;
      const Eigen::Vector3d w(1 - w1 - w2, w1, w2);
      const double score = w.minCoeff();
      if (score > best) {
        best = score;
        bt = t;
        bw = w;
      }
      if (best >= 0) break;
    }
    if (bt < 0) throw InputError("upsample: panel " + std::to_string(f.panel_of[i]) + " has no coarse triangle");
    bw = bw.cwiseMax(0.0);
    bw /= bw.sum();
    for (int k = 0; k < 3; ++k) trip.emplace_back(i, c.faces(bt, k), bw[k]);
  }
  Eigen::SparseMatrix<double> U(f.rest.rows(), c.rest.rows());
  U.setFromTriplets(trip.begin(), trip.end());
  return U;
}

Eigen::SparseMatrix<double> welded_upsampling_matrix(const Garment& c, const Garment& f) {
  Eigen::SparseMatrix<double> W = f.welding.weld_matrix() * upsampling_matrix(c, f) * c.welding.unweld_matrix();
  W.prune(0.0);
  return W;
}

RowMatrixX3d upsample(const Eigen::SparseMatrix<double>& U, const RowMatrixX3d& coarse) { return U * coarse; }

}  // namespace vfit::sim
