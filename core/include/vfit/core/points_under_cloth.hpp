#pragma once
/// \file points_under_cloth.hpp
/// Body vertices that a cloth's triangles do not clear: the triangle-level half of body–cloth
/// contact. Vertex and edge-midpoint contacts keep the cloth's own points outside the body, but a
/// body feature narrower than a cloth triangle (a nipple, a shoulder tip, a hip bone under a 5 cm
/// triangle) can still pass through the triangle's interior with every cloth point outside. The
/// test here looks from the body side (as the vertex–triangle pairs of Bridson, Fedkiw & Anderson
/// 2002, section 7.1, with the body vertex as the point): for a body vertex b with outward normal
/// n, the cloth triangle t met by the line b + s·n, and the height s of the meeting point h =
/// Σ w_k y_k (barycentric weights w on t), b is under-cleared when s < `clearance` — the cloth is
/// closer than that above b, or (s < 0) b has come through it. Moving h out along n to
/// b + clearance·n removes the contact; h is a fixed combination of t's vertices for given w, so
/// it enters a penalty or a projection as any other contact point does.
///
/// The search is local, for fixed topologies: each candidate cloth face starts from body vertices
/// near it (`seeds`, e.g. BodyProximity's walk ends) and floods the body's vertex graph over the
/// vertices whose projection on the face's plane lies in the face grown by 15 % and within
/// depth + clearance + 5 mm of the plane (a seed outside that region starts nothing), so no spatial
/// tree is rebuilt per query.
#include "vfit/core/mesh.hpp"

#include <Eigen/Core>

#include <vector>

namespace vfit {

struct PointUnderCloth {
  int body_vertex = -1;
  int face = -1;                                  ///< cloth face met by the body vertex's normal line
  Eigen::Vector3d weights = Eigen::Vector3d::Zero();  ///< barycentric weights of the meeting point on the face
  double height = 0;                              ///< s, m: the meeting point's height above the body vertex along its normal
  double cosine = 1;                              ///< |n_b · n_t|: the body vertex's normal against the face's
  Eigen::Vector3d face_normal = Eigen::Vector3d::UnitZ();  ///< n_t, the face's unit normal, turned to the body vertex's side (n_t · n_b > 0)
};

/// A weight in [0, 1] that takes a body point's contact smoothly to 0 towards the search's cuts
/// (its cosine down to `min_cosine`, its height down to −depth), so that a contact force does not
/// jump when a point leaves the search: smoothstep over the last 0.3 of cosine and the last 40 %
/// of the depth.
double points_under_cloth_taper(const PointUnderCloth& p, const struct PointsUnderClothOptions& options);

struct PointsUnderClothOptions {
  double clearance = 0.0015;  ///< m: body vertices with the cloth closer than this above them are reported
  double depth = 0.01;        ///< m: how far behind a body vertex (s < 0) a cloth triangle still counts as passed through
  /// Smallest |n_b · n_t| (body vertex normal against the face normal) for a meeting to count:
  /// a face seen edge-on from the body vertex is another contact's business (its own vertices').
  double min_cosine = 0.3;
  /// The flood keeps to body vertices whose projection on the face's plane lies in the face grown
  /// by this share of its size (barycentric): wider finds body vertices under oblique faces.
  double grow = 0.15;
  /// A seed outside a face's region first walks down the body's vertex graph to the vertex
  /// closest to the face (Ericson's point–triangle distance): robust to seeds far from where the
  /// body comes under the face (a 15 cm face over a 4 cm ball, whose corners' nearest body
  /// vertices lie on the ball's sides), at the price of the walks.
  bool walk_seeds = false;
};

/// Every (body vertex, cloth face) pair among `faces_to_test` (indices into `F`) with the face met
/// by the body vertex's normal line at a height s < clearance and s > −depth. `Y` (#Vc×3, m) and
/// `F` are the cloth, `B` / `N` (#Vb×3) the body's vertices and outward unit vertex normals,
/// `body_neighbours` its vertex adjacency; `seeds` holds `seeds_per_face` body vertices for each
/// face of `faces_to_test` in turn (−1: none), points where the flood starts: the body vertices
/// nearest its corners, and nearest its edge midpoints (a face whose corners are far from the body
/// while its middle touches a shoulder would otherwise start its flood far from where it touches).
/// A body vertex is reported once per face it meets (two cloth layers above it: twice).
std::vector<PointUnderCloth> points_under_cloth(const RowMatrixX3d& Y, const RowMatrixX3i& F,
                                                const std::vector<int>& faces_to_test, const RowMatrixX3d& B,
                                                const RowMatrixX3d& N,
                                                const std::vector<std::vector<int>>& body_neighbours,
                                                const std::vector<int>& seeds, int seeds_per_face,
                                                const PointsUnderClothOptions& options = {});

}  // namespace vfit
