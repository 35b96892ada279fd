#pragma once
/// \file panel_mesh.hpp
/// Triangulating the panels of a pattern for simulation.
///
/// Method: CGAL constrained Delaunay triangulation of each outline, then Delaunay refinement
/// (Ruppert / Shewchuk, `CGAL::refine_Delaunay_mesh_2`) to a target edge length with a minimum
/// angle bound. Both edges of every seam are discretised with the same number of points at the
/// same normalised arc lengths; when refinement splits a boundary segment, the matching point
/// is added to the partner edge and the panels are meshed again, until every seam pairs vertex
/// to vertex.
#include "vfit/core/mesh.hpp"
#include "vfit/patterns/pattern.hpp"

#include <vector>

namespace vfit::patterns {

using RowMatrixX2d = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;

/// One meshed panel in material space.
struct PanelMesh {
  std::string panel;
  RowMatrixX2d X;   ///< #V×2 material (flat) coordinates, m
  RowMatrixX3i F;   ///< #F×3, counter-clockwise
  /// For each outline edge (same order as Panel::edges), its boundary vertices from the edge's
  /// start to its end, corners included.
  std::vector<std::vector<int>> edge_vertices;
};

/// A stitch: vertex `va` of panel `pa` is sewn to vertex `vb` of panel `pb`.
struct Stitch {
  int pa, va, pb, vb;
};

struct MeshOptions {
  double edge_length = 0;       ///< m; 0 = the pattern file's default
  double min_angle_deg = 25.0;  ///< refinement angle bound
  int max_rounds = 12;          ///< seam-matching remeshing rounds before giving up
};

struct MeshQuality {
  int vertices = 0, triangles = 0;
  double min_angle_deg = 0;        ///< smallest triangle angle
  double mean_min_angle_deg = 0;   ///< mean over triangles of their smallest angle
  double below_bound_fraction = 0; ///< share of triangles with an angle below the bound
  double max_edge = 0, mean_edge = 0;  ///< m
};

struct MeshedPattern {
  std::vector<PanelMesh> panels;
  std::vector<Stitch> stitches;
  int rounds = 0;  ///< remeshing rounds needed to match the seams
  /// All panels as one flat mesh (z = 0), panels laid side by side; vertex order = panel order.
  TriMesh flat_layout(double gap = 0.05) const;
  /// Offset of each panel's first vertex in the concatenated vertex order.
  std::vector<int> vertex_offsets() const;
  int num_vertices() const;
  MeshQuality quality(double bound_deg = 25.0) const;
};

/// Meshes every panel; throws Error if the seams cannot be matched within max_rounds.
MeshedPattern mesh_pattern(const Pattern& pattern, const MeshOptions& options = {});

}  // namespace vfit::patterns
