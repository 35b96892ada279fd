#pragma once
/// \file mesh.hpp
/// The triangle mesh value type that flows through vfit, and small geometric helpers.
///
/// Positions are a row-major #V×3 matrix in metres, so that the flat DOF vector of a mesh is
/// `x0 y0 z0 x1 y1 z1 …` (see `flat()`); faces are a row-major #F×3 matrix of 0-based vertex
/// indices, counter-clockwise seen from outside.
#include <Eigen/Core>

#include <string>
#include <utility>
#include <vector>

namespace vfit {

using RowMatrixX3d = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using RowMatrixX3i = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;
using RowMatrixX2i = Eigen::Matrix<int, Eigen::Dynamic, 2, Eigen::RowMajor>;

/// A triangle mesh: V (#V×3, metres) and F (#F×3, 0-based, CCW from outside).
struct TriMesh {
  RowMatrixX3d V;
  RowMatrixX3i F;

  int num_vertices() const { return static_cast<int>(V.rows()); }
  int num_faces() const { return static_cast<int>(F.rows()); }
  /// The positions as one flat vector of length 3·#V (a view, no copy).
  Eigen::Map<Eigen::VectorXd> flat() { return {V.data(), V.size()}; }
  Eigen::Map<const Eigen::VectorXd> flat() const { return {V.data(), V.size()}; }
};

/// Unit face normals, #F×3 (zero for degenerate faces).
RowMatrixX3d face_normals(const RowMatrixX3d& V, const RowMatrixX3i& F);
/// Area-weighted unit vertex normals, #V×3.
RowMatrixX3d vertex_normals(const RowMatrixX3d& V, const RowMatrixX3i& F);
/// Face areas in m², length #F.
Eigen::VectorXd face_areas(const RowMatrixX3d& V, const RowMatrixX3i& F);
/// Total surface area in m².
double surface_area(const RowMatrixX3d& V, const RowMatrixX3i& F);
/// Unique undirected edges (i < j), #E×2, sorted lexicographically.
RowMatrixX2i unique_edges(const RowMatrixX3i& F);
/// Edges used by exactly one face (the open boundary), #B×2 as they appear in the faces.
RowMatrixX2i boundary_edges(const RowMatrixX3i& F);
/// Where contact points sit along an open boundary edge besides its midpoint (shares t of the
/// edge from its first vertex): a hem or an armhole has no face beyond it for a body point to
/// meet, so its edges get a point at every eighth of their length.
inline constexpr double kBoundaryEdgeFractions[] = {0.125, 0.25, 0.375, 0.625, 0.75, 0.875};
/// Contact points on the edges E (rows of vertex pairs) of mesh F, as (row of E, t) for the point
/// (1 − t)·x_a + t·x_b: each edge's midpoint (t = ½), followed, for an edge on the open boundary of
/// F, by kBoundaryEdgeFractions.
std::vector<std::pair<Eigen::Index, double>> edge_contact_points(const RowMatrixX2i& E, const RowMatrixX3i& F);
/// For every vertex, its neighbouring vertices (sorted, unique). Size #V.
std::vector<std::vector<int>> vertex_adjacency(const RowMatrixX3i& F, int num_vertices);
/// Axis-aligned bounds: (min, max) corners.
std::pair<Eigen::Vector3d, Eigen::Vector3d> bounding_box(const RowMatrixX3d& V);

/// Throws InputError("<what>: …") when any entry of V is NaN or infinite, or when a face index
/// is out of range. `what` names the data (a file, a stage) for the message.
void check_mesh(const TriMesh& mesh, const std::string& what);
/// Throws InputError when any entry is not finite.
void check_finite(const Eigen::Ref<const Eigen::MatrixXd>& X, const std::string& what);

/// Splits quads into triangles along the 0–2 diagonal: #Q×4 → #2Q×3, keeping the orientation.
RowMatrixX3i triangulate_quads(const Eigen::Matrix<int, Eigen::Dynamic, 4, Eigen::RowMajor>& Q);

/// Drops unreferenced vertices; returns the compacted mesh and, for each old vertex, its new
/// index (or -1).
std::pair<TriMesh, std::vector<int>> remove_unreferenced(const TriMesh& mesh);

}  // namespace vfit
