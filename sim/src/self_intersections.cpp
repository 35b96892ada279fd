#include "vfit/sim/self_intersections.hpp"

#include "vfit/core/error.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <vector>

namespace vfit::sim {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;
}  // namespace

int count_self_intersections(const TriMesh& m) { return static_cast<int>(self_intersecting_pairs(m).size()); }

std::vector<std::pair<int, int>> self_intersecting_pairs(const TriMesh& m) {
  std::vector<std::pair<int, int>> out;
  if (m.F.rows() == 0) return out;
  // Through a polygon soup: orienting it duplicates the vertices where the faces around one are
  // not a single fan, so that any welded garment becomes a valid Surface_mesh; each face keeps
  // its index, and each soup point its original vertex.
  std::vector<K::Point_3> points;
  points.reserve(static_cast<size_t>(m.V.rows()));
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) points.emplace_back(m.V(i, 0), m.V(i, 1), m.V(i, 2));
  std::vector<std::array<std::size_t, 3>> faces(static_cast<size_t>(m.F.rows()));
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      if (m.F(f, k) < 0 || m.F(f, k) >= m.V.rows()) throw Error("self-intersections: face index out of range");
      faces[static_cast<size_t>(f)][static_cast<size_t>(k)] = static_cast<std::size_t>(m.F(f, k));
    }
  const std::vector<std::array<std::size_t, 3>> original = faces;
  const size_t n_points = points.size();
  PMP::orient_polygon_soup(points, faces);
  // Points added by the orientation are copies of original vertices: map them back by position.
  std::vector<std::size_t> origin(points.size());
  for (size_t i = 0; i < n_points; ++i) origin[i] = i;
  for (size_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k)
      if (faces[f][k] >= n_points)
        for (int j = 0; j < 3; ++j)
          if (points[faces[f][k]] == points[original[f][j]]) origin[faces[f][k]] = original[f][j];
  Mesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, faces, mesh);
  if (mesh.number_of_faces() != faces.size()) throw Error("self-intersections: the faces do not make a surface");
  std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> pairs;
  PMP::self_intersections(mesh, std::back_inserter(pairs));
  for (const auto& [a, b] : pairs) {
    // Faces are added in soup order, so face i of the mesh is soup face i.
    const auto& fa = faces[static_cast<size_t>(a.idx())];
    const auto& fb = faces[static_cast<size_t>(b.idx())];
    bool shared = false;
    for (std::size_t u : fa)
      for (std::size_t v : fb) shared = shared || origin[u] == origin[v];
    if (!shared) out.emplace_back(std::min<int>(a.idx(), b.idx()), std::max<int>(a.idx(), b.idx()));
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace vfit::sim
