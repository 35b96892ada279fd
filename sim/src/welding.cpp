#include "vfit/sim/welding.hpp"

#include "vfit/core/error.hpp"

#include <numeric>
#include <string>

namespace vfit::sim {

namespace {
int find(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}
}  // namespace

Welding make_welding(int n, const std::vector<std::pair<int, int>>& pairs) {
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (const auto& [i, j] : pairs) {
    if (i < 0 || i >= n || j < 0 || j >= n)
      throw Error("welding: vertex pair (" + std::to_string(i) + ", " + std::to_string(j) + ") outside 0.." + std::to_string(n - 1));
    parent[find(parent, i)] = find(parent, j);
  }
  Welding w;
  w.of.assign(n, -1);
  std::vector<int> index_of_root(n, -1);
  for (int i = 0; i < n; ++i) {
    const int r = find(parent, i);
    if (index_of_root[r] < 0) index_of_root[r] = w.count++;
    w.of[i] = index_of_root[r];
  }
  return w;
}

RowMatrixX3d Welding::weld(const RowMatrixX3d& X) const {
  if (X.rows() != unwelded())
    throw Error("welding: " + std::to_string(X.rows()) + " rows, expected " + std::to_string(unwelded()));
  RowMatrixX3d Y = RowMatrixX3d::Zero(count, 3);
  Eigen::VectorXd n = Eigen::VectorXd::Zero(count);
  for (size_t i = 0; i < of.size(); ++i) {
    Y.row(of[i]) += X.row(static_cast<Eigen::Index>(i));
    n(of[i]) += 1;
  }
  for (int m = 0; m < count; ++m) Y.row(m) /= n(m);
  return Y;
}

RowMatrixX3d Welding::unweld(const RowMatrixX3d& Y) const {
  if (Y.rows() != count) throw Error("welding: " + std::to_string(Y.rows()) + " rows, expected " + std::to_string(count));
  RowMatrixX3d X(of.size(), 3);
  for (size_t i = 0; i < of.size(); ++i) X.row(static_cast<Eigen::Index>(i)) = Y.row(of[i]);
  return X;
}

RowMatrixX3i Welding::weld_faces(const RowMatrixX3i& F) const {
  RowMatrixX3i W = F;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      if (F(f, k) < 0 || F(f, k) >= unwelded()) throw Error("welding: face " + std::to_string(f) + " has a vertex out of range");
      W(f, k) = of[F(f, k)];
    }
  return W;
}

Eigen::SparseMatrix<double> Welding::weld_matrix() const {
  Eigen::VectorXd n = Eigen::VectorXd::Zero(count);
  for (int m : of) n(m) += 1;
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(of.size());
  for (size_t i = 0; i < of.size(); ++i) t.emplace_back(of[i], static_cast<int>(i), 1.0 / n(of[i]));
  Eigen::SparseMatrix<double> G(count, unwelded());
  G.setFromTriplets(t.begin(), t.end());
  return G;
}

Eigen::SparseMatrix<double> Welding::unweld_matrix() const {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(of.size());
  for (size_t i = 0; i < of.size(); ++i) t.emplace_back(static_cast<int>(i), of[i], 1.0);
  Eigen::SparseMatrix<double> S(unwelded(), count);
  S.setFromTriplets(t.begin(), t.end());
  return S;
}

}  // namespace vfit::sim
