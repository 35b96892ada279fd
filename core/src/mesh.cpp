#include "vfit/core/mesh.hpp"

#include "vfit/core/error.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <set>
#include <cmath>
#include <map>
#include <sstream>

namespace vfit {

namespace {
Eigen::Vector3d row(const RowMatrixX3d& V, int i) { return V.row(i).transpose(); }
}  // namespace

RowMatrixX3d face_normals(const RowMatrixX3d& V, const RowMatrixX3i& F) {
  RowMatrixX3d N(F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d n = (row(V, F(f, 1)) - row(V, F(f, 0))).cross(row(V, F(f, 2)) - row(V, F(f, 0)));
    const double len = n.norm();
    N.row(f) = len > 0 ? Eigen::RowVector3d((n / len).transpose()) : Eigen::RowVector3d::Zero();
  }
  return N;
}

RowMatrixX3d vertex_normals(const RowMatrixX3d& V, const RowMatrixX3i& F) {
  RowMatrixX3d N = RowMatrixX3d::Zero(V.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    // The unnormalised cross product is the area-weighted normal (twice the area).
    const Eigen::RowVector3d n =
        (row(V, F(f, 1)) - row(V, F(f, 0))).cross(row(V, F(f, 2)) - row(V, F(f, 0))).transpose();
    for (int k = 0; k < 3; ++k) N.row(F(f, k)) += n;
  }
  for (Eigen::Index i = 0; i < N.rows(); ++i) {
    const double len = N.row(i).norm();
    if (len > 0) N.row(i) /= len;
  }
  return N;
}

Eigen::VectorXd face_areas(const RowMatrixX3d& V, const RowMatrixX3i& F) {
  Eigen::VectorXd A(F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    A(f) = 0.5 * (row(V, F(f, 1)) - row(V, F(f, 0))).cross(row(V, F(f, 2)) - row(V, F(f, 0))).norm();
  return A;
}

double surface_area(const RowMatrixX3d& V, const RowMatrixX3i& F) { return face_areas(V, F).sum(); }

RowMatrixX2i unique_edges(const RowMatrixX3i& F) {
  std::vector<std::pair<int, int>> e;
  e.reserve(F.rows() * 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      e.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end()), e.end());
  RowMatrixX2i E(e.size(), 2);
  for (size_t i = 0; i < e.size(); ++i) E.row(i) << e[i].first, e[i].second;
  return E;
}

RowMatrixX2i boundary_edges(const RowMatrixX3i& F) {
  std::map<std::pair<int, int>, std::pair<int, std::pair<int, int>>> count;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      auto& c = count[{std::min(a, b), std::max(a, b)}];
      ++c.first;
      c.second = {a, b};
    }
  std::vector<std::pair<int, int>> out;
  for (const auto& [key, c] : count)
    if (c.first == 1) out.push_back(c.second);
  RowMatrixX2i B(out.size(), 2);
  for (size_t i = 0; i < out.size(); ++i) B.row(i) << out[i].first, out[i].second;
  return B;
}

std::vector<std::pair<Eigen::Index, double>> edge_contact_points(const RowMatrixX2i& E, const RowMatrixX3i& F) {
  std::set<std::pair<int, int>> boundary;
  const RowMatrixX2i Bd = boundary_edges(F);
  for (Eigen::Index e = 0; e < Bd.rows(); ++e) boundary.insert(std::minmax(Bd(e, 0), Bd(e, 1)));
  std::vector<std::pair<Eigen::Index, double>> points;
  for (Eigen::Index e = 0; e < E.rows(); ++e) {
    points.emplace_back(e, 0.5);
    if (boundary.count(std::minmax(E(e, 0), E(e, 1))))
      for (const double t : kBoundaryEdgeFractions) points.emplace_back(e, t);
  }
  return points;
}

std::vector<std::vector<int>> vertex_adjacency(const RowMatrixX3i& F, int num_vertices) {
  std::vector<std::vector<int>> adj(num_vertices);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      adj[a].push_back(b);
      adj[b].push_back(a);
    }
  for (auto& a : adj) {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
  }
  return adj;
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> bounding_box(const RowMatrixX3d& V) {
  if (V.rows() == 0) return {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  return {V.colwise().minCoeff().transpose(), V.colwise().maxCoeff().transpose()};
}

void check_finite(const Eigen::Ref<const Eigen::MatrixXd>& X, const std::string& what) {
  for (Eigen::Index j = 0; j < X.cols(); ++j)
    for (Eigen::Index i = 0; i < X.rows(); ++i)
      if (!std::isfinite(X(i, j))) {
        std::ostringstream msg;
        msg << what << ": non-finite value " << X(i, j) << " at row " << i << ", column " << j;
        throw InputError(msg.str());
      }
}

void check_mesh(const TriMesh& mesh, const std::string& what) {
  check_finite(mesh.V, what);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (mesh.F(f, k) < 0 || mesh.F(f, k) >= mesh.V.rows()) {
        std::ostringstream msg;
        msg << what << ": face " << f << " references vertex " << mesh.F(f, k) << " but the mesh has "
            << mesh.V.rows() << " vertices";
        throw InputError(msg.str());
      }
}

RowMatrixX3i triangulate_quads(const Eigen::Matrix<int, Eigen::Dynamic, 4, Eigen::RowMajor>& Q) {
  RowMatrixX3i F(2 * Q.rows(), 3);
  for (Eigen::Index q = 0; q < Q.rows(); ++q) {
    F.row(2 * q) << Q(q, 0), Q(q, 1), Q(q, 2);
    F.row(2 * q + 1) << Q(q, 0), Q(q, 2), Q(q, 3);
  }
  return F;
}

std::pair<TriMesh, std::vector<int>> remove_unreferenced(const TriMesh& mesh) {
  std::vector<int> map(mesh.V.rows(), -1);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) map[mesh.F(f, k)] = 0;
  int n = 0;
  for (auto& m : map)
    if (m == 0) m = n++;
  TriMesh out;
  out.V.resize(n, 3);
  for (size_t i = 0; i < map.size(); ++i)
    if (map[i] >= 0) out.V.row(map[i]) = mesh.V.row(i);
  out.F.resize(mesh.F.rows(), 3);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) out.F(f, k) = map[mesh.F(f, k)];
  return {out, map};
}

}  // namespace vfit
