#pragma once
/// \file body_curvature.hpp
/// The curvature of the body surface at a skin vertex, for the Laplace pressure of a fit report.
///
/// Method: CGAL's jet fitting (Cazals & Pouget 2005, "Estimating differential quantities using
/// polynomial fitting of osculating jets"): a degree-2 height function fitted to the vertex and
/// its 2-ring, read as a Monge form with principal curvatures k1, k2 and directions d1, d2,
/// oriented by the outward vertex normal. Returned as the tensor
///   C = −(k1 d1d1ᵀ + k2 d2d2ᵀ)  (1/m),
/// with CGAL's sign flipped so that a convex surface (a cylinder seen from outside) has a positive
/// curvature along its bending direction: C(d) = dᵀCd = 1/R across a cylinder of radius R, 0 along it.
#include "vfit/core/mesh.hpp"

#include <Eigen/Core>

#include <vector>

namespace vfit::fit {

/// C at vertex `v` of the surface (positions V, outward unit normals N, vertex adjacency).
/// Falls back to zero where the neighbourhood has fewer than 6 points.
Eigen::Matrix3d curvature_tensor(const RowMatrixX3d& V, const RowMatrixX3d& N,
                                 const std::vector<std::vector<int>>& adjacency, int v);

}  // namespace vfit::fit
