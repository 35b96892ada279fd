#pragma once
/// \file self_contact.hpp
/// Cloth self-contact: the proximities of a cloth with itself, as in Bridson, Fedkiw & Anderson
/// 2002, "Robust treatment of collisions, contact and friction for cloth animation", section 7.1:
/// a vertex near a triangle it is not a corner of, and an edge near an edge it shares no vertex
/// with, closer than the cloth's thickness; found with CGAL AABB trees over the cloth's
/// triangles and edges. Each proximity is a point pair x_a − x_b = Σ_k c_k x_{v_k} over four
/// cloth vertices (vertex–triangle: c = (1, −w_0, −w_1, −w_2) with the triangle point's
/// barycentric weights w; edge–edge: c = (1 − s, s, −(1 − t), −t) with the closest points'
/// parameters s, t); the integrator applies self_contact_energy (energies.hpp) to it.
#include "vfit/core/mesh.hpp"

#include <Eigen/Core>

#include <array>
#include <vector>

namespace vfit::sim {

struct SelfContact {
  std::array<int, 4> vertices{};  ///< the four cloth vertices
  Eigen::Vector4d coefficients;   ///< c: the separation is r = Σ c_k x_{v_k} (Σ c_k = 0)
  Eigen::Vector3d normal;         ///< unit, along r (the triangle's normal when r vanishes)
  double distance = 0;            ///< m, |r| when found
  bool edge_edge = false;
};

/// Every vertex–triangle and edge–edge proximity of the cloth (positions X, faces F) closer than
/// `reach + travel[a] + max(travel)` (m; `travel`: how far each vertex may move this step, empty
/// for none), leaving out pairs that share a vertex and vertices that are `skip`ped (pinned).
/// Deterministic order.
std::vector<SelfContact> find_self_contacts(const RowMatrixX3d& X, const RowMatrixX3i& F, double reach,
                                            const std::vector<double>& travel = {}, const std::vector<bool>& skip = {});

/// Parameters (s, t) ∈ [0,1]² of the closest points p0 + s(p1 − p0), q0 + t(q1 − q0) of two
/// segments (Ericson 2005, "Real-Time Collision Detection", section 5.1.9).
Eigen::Vector2d closest_segment_parameters(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                                           const Eigen::Vector3d& q1);

}  // namespace vfit::sim
