#pragma once
/// \file section.hpp
/// Horizontal cross-sections of a triangle mesh, as a tape measure sees them.
#include "vfit/core/mesh.hpp"

#include <Eigen/Core>

#include <vector>

namespace vfit::body {

/// A polyline in the horizontal (x, z) plane, metres. `closed` when it returns to its start.
struct SectionLoop {
  std::vector<Eigen::Vector2d> points;
  bool closed = false;
  double perimeter() const;
  /// Perimeter of the convex hull of the points (CGAL), the length a tape spans across hollows.
  double hull_perimeter() const;
  double min_x() const;
  double max_x() const;
  double max_z() const;
};

/// Slices a mesh by horizontal planes. Faces are bucketed by height once, so many levels of the
/// same mesh are cheap. `face_mask` (optional, one flag per face) restricts the slice.
class Slicer {
public:
  Slicer(const TriMesh& mesh, std::vector<bool> face_mask = {});
  /// The loops cut by the plane y = `y`, each chained through shared mesh edges.
  std::vector<SectionLoop> slice(double y) const;
  /// The loop spanning x = 0 with the largest x-extent (the torso), or an empty loop.
  SectionLoop central_loop(double y) const;

private:
  TriMesh m_mesh;  // a copy: the slicer may outlive its argument
  std::vector<int> m_faces;  // faces sorted by their min y
  std::vector<double> m_ymin, m_ymax;
  double m_max_extent = 0;
};

}  // namespace vfit::body
