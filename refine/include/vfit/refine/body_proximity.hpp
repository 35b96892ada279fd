#pragma once
/// \file body_proximity.hpp
/// Nearest body-surface points for many garment vertices, fast, by exploiting that body and
/// garment topologies are fixed: each garment vertex keeps a hint (a body vertex index) from
/// the previous query, walks greedily over the body's vertex adjacency to the nearest vertex
/// (looking over the 2-ring at each local minimum of the 1-ring: in folds such as the one under
/// the bust the 1-ring minimum is often on the wrong side), then projects onto that vertex's incident triangles (Ericson's closest point, core/triangle_closest_point.hpp; CGAL's projection gave the same points 9 % slower).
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

/// What the queries need of one body pose, computed once per body (BodyProximity::surface) and
/// shared, read-only, by every BodyProximity of the topology it was made for — the refiners of
/// a garment's sizes and the fit measurer of one report compute it once, not once each.
struct BodySurface {
  RowMatrixX3d V;            ///< positions, m
  RowMatrixX3d N;            ///< outward unit vertex normals
  Eigen::VectorXd radius;    ///< per vertex: how far its triangles leave its tangent plane, m
};

class BodyProximity {
public:
  /// The body topology (faces); the body's vertex positions come with each query.
  explicit BodyProximity(const RowMatrixX3i& body_faces);
  /// The surface quantities of the body positions `B` (#Vb×3, m) on this topology. Throws
  /// InputError for another vertex count.
  std::shared_ptr<const BodySurface> surface(const RowMatrixX3d& B) const;
  /// Sets the body (normals and cull radii), once per body.
  void set_body(const RowMatrixX3d& B) { set_body(surface(B)); }
  /// Sets a body whose surface was computed before (by any BodyProximity of this topology).
  /// Throws InputError for another vertex count.
  void set_body(std::shared_ptr<const BodySurface> surface);
  /// The body set last (null before the first set_body).
  const std::shared_ptr<const BodySurface>& body() const { return m_surface; }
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
  const RowMatrixX3d& body_normals() const { return m_surface->N; }
  /// Forgets the hints (the next query seeds them again).
  void reset() { m_hint.clear(); }
  /// The hints (one body vertex per queried row), to keep for a later query of the same rows.
  const std::vector<int>& hints() const { return m_hint; }
  /// Starts the next query's walks from `hints` (one body vertex per row of that query, e.g.
  /// the hints() of an earlier query of the same garment on another body); empty: seed afresh.
  /// Throws Error for a vertex outside the body.
  void set_hints(std::vector<int> hints);

private:
  RowMatrixX3i m_faces;
  std::vector<std::vector<int>> m_vertex_neighbours, m_vertex_faces;
  /// Per vertex v, m_ring[m_ring_start[v] .. m_ring_mid[v]) is its 1-ring and
  /// m_ring[m_ring_mid[v] .. m_ring_start[v+1]) the rest of its 2-ring (the walk's candidates).
  std::vector<int> m_ring, m_ring_start, m_ring_mid;
  std::vector<int> m_hint;
  struct SeedTree;                     ///< nanoflann k-d tree over the body set last, built on first need
  std::shared_ptr<SeedTree> m_tree;
  std::shared_ptr<const BodySurface> m_surface;
  void query_row(const RowMatrixX3d& Y, int i, double reach, Proximity& out);
};

}  // namespace vfit::refine
