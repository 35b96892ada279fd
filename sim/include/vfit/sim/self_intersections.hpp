#pragma once
/// \file self_intersections.hpp
/// Counting where a cloth passes through itself: pairs of triangles of one mesh that intersect
/// (CGAL's Polygon_mesh_processing::self_intersections, exact predicates, on a Surface_mesh built
/// from the triangles), leaving out pairs that share a vertex — neighbours meet at their shared
/// vertex or edge by construction, and a fold tight enough to make neighbours cross is counted
/// through the pairs beside it. Meant for welded garments (garment.hpp): seam copies would count
/// as vertices of different triangles.
#include "vfit/core/mesh.hpp"

#include <utility>
#include <vector>

namespace vfit::sim {

/// The intersecting triangle pairs of `mesh` that share no vertex, as face indices (a < b),
/// sorted. Throws Error when the faces do not make a valid surface (an edge in more than two
/// triangles).
std::vector<std::pair<int, int>> self_intersecting_pairs(const TriMesh& mesh);

/// The number of those pairs.
int count_self_intersections(const TriMesh& mesh);

}  // namespace vfit::sim
