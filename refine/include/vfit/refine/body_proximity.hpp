#pragma once
/// \file body_proximity.hpp
/// Nearest body-surface points for many garment vertices, fast, by exploiting that body and
/// garment topologies are fixed: each garment vertex keeps a hint (a body vertex index) from
/// the previous query, walks greedily over the body's vertex adjacency to the nearest vertex
/// (looking over the 2-ring at each local minimum of the 1-ring: in folds such as the one under
/// the bust the 1-ring minimum is often on the wrong side), then projects onto that vertex's incident triangles (CGAL's point–triangle projection).
/// The first query of a garment seeds the hints with an exact nearest-vertex search in a
/// nanoflann k-d tree. A walk ends in a local minimum of the vertex distance, so the result is
/// the exact closest point of the surface near that vertex; the refinement's tests check it
/// against the exact CGAL AABB-tree distance, and the Table 1 evaluation counts the vertices left
/// inside with an independent winding-number test.
///
/// A vertex whose height above the tangent plane of its nearest body vertex v, less how far the
/// triangles around v leave that plane, exceeds `reach` is reported as far (distance = +inf)
/// without a triangle projection: it is provably farther than `reach` from those triangles.
#include "vfit/core/mesh.hpp"

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace vfit::refine {

struct Proximity {
  Eigen::VectorXd distance;  ///< signed, m (negative inside); +inf where culled as far
  RowMatrixX3d point;        ///< closest body point (valid where distance is finite)
  RowMatrixX3d normal;       ///< outward unit normal there (interpolated vertex normal)
  Eigen::VectorXd bound;     ///< a lower bound of the unsigned distance, m (|distance| where not culled)
};

class BodyProximity {
public:
  /// The body topology (faces); the body's vertex positions come with each query.
  explicit BodyProximity(const RowMatrixX3i& body_faces);
  /// Sets the body positions (#Vb×3, m): normals and cull radii, once per body.
  void set_body(const RowMatrixX3d& B);
  /// Queries every row of `Y` (garment positions, m) against the body set last. Exact for
  /// vertices inside the body or within `reach` (m) of it; the others may be culled as far.
  Proximity query(const RowMatrixX3d& Y, double reach);
  /// Re-queries only `rows` of `Y`, updating `result` in place.
  void update(const RowMatrixX3d& Y, double reach, const std::vector<int>& rows, Proximity& result);
  /// set_body(B) then query(Y, reach).
  Proximity query(const RowMatrixX3d& B, const RowMatrixX3d& Y, double reach) {
    set_body(B);
    return query(Y, reach);
  }
  /// Starts row `row`'s next walk from row `from`'s nearest body vertex (a point known to be
  /// near it, e.g. an edge midpoint next to its vertex). Both rows must have been queried once.
  void share_hint(int row, int from) { m_hint.at(row) = m_hint.at(from); }
  /// The body vertex nearest to row `row` of the last query (its walk's end).
  int nearest_vertex(int row) const { return m_hint.at(row); }
  /// The body's vertex adjacency (sorted neighbours of each vertex).
  const std::vector<std::vector<int>>& vertex_neighbours() const { return m_vertex_neighbours; }
  /// Outward unit vertex normals of the body set last.
  const RowMatrixX3d& body_normals() const { return m_N; }
  /// Forgets the hints (the next query seeds them again).
  void reset() { m_hint.clear(); }

private:
  RowMatrixX3i m_faces;
  std::vector<std::vector<int>> m_vertex_neighbours, m_vertex_faces;
  std::vector<int> m_hint;
  struct SeedTree;                     ///< nanoflann k-d tree over the body set last, built on first need
  std::shared_ptr<SeedTree> m_tree;
  RowMatrixX3d m_B, m_N;
  Eigen::VectorXd m_radius;  ///< per body vertex: how far its triangles leave its tangent plane, m
  void query_row(const RowMatrixX3d& Y, int i, double reach, Proximity& out);
};

}  // namespace vfit::refine
