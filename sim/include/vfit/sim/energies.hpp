#pragma once
/// \file energies.hpp
/// The elastic and contact energies of the mass-spring cloth, each as a value / gradient /
/// Hessian triple on fixed-size stencils (positions in m, energies in J). Tests compare every
/// gradient and Hessian with finite differences.
///
/// - Spring (stretch, shear, stitches): E = ½ k (|xi − xj| − L)², k in N/m, L in m. Its Hessian
///   can be projected to positive semi-definite by dropping the negative transverse term of a
///   compressed spring (Choi & Ko 2002), which keeps the implicit system SPD. With a soft
///   compression (below), the implicit stepper's Hessian also keeps the tensile k along a spring
///   compressed by less than compression_bound_strain, blending to the true stiffness there
///   (`bound_compression`; the static solve, which has a line search, uses the true one): an
///   upper bound of its stiffness, so that one linearised implicit step cannot overshoot when
///   a spring crosses its rest length and meets the 1000× stiffer tension
///   (measured with the true compressive stiffness in the matrix: a released sheet's energy
///   rose 3.6× in one step, ClothSim.EnergyDoesNotIncreaseUnderDampingWithoutExternalForces).
/// - Quadratic bending (Bergou, Wardetzky, Harmon, Zorin & Grinspun 2006, "A quadratic bending
///   model for inextensible surfaces"): for each interior edge with vertices (x0, x1) and
///   opposite vertices x2, x3, E = ½ · B/c · 3/(A0 + A1) · |Σ_i K_i x_i|² with cotangent weights K
///   from the flat rest state. The Hessian is constant; Σ K_i x_i = 0 for any flat state.
///   c = bending_calibration makes B the plate's bending rigidity in N·m (moment B·κ): summed
///   over a CGAL Delaunay meshing, the uncalibrated energy of a flat sheet bent to a cylinder of
///   radius R — its vertices placed on the cylinder, the axis's direction averaged — is
///   3.45 × ½·B·A/R² (measured, independent of R and the edge length within 2 %; the edge
///   Laplacian's cotangents lack the ½ of the vertex Laplacian and a generic triangulation
///   adds its own constant). But that sampled cylinder is not the discrete energy's minimum:
///   with the sheet's border held on the cylinder and its inside free, the vertices move by
///   micrometres off it and the inside's energy falls to 0.935 of it (0.932-0.940 measured at 2
///   and 4 mm edges, for axes along and across the edges, the same for the knit and the woven:
///   it is the stencils' own slack, not a trade with the membrane). Cloth at rest is so relaxed,
///   so c = 3.45 × 0.935 = 3.23. (With 3.45 Peirce's cantilever measured 0.80-0.87 of each
///   fabric's B.) Each stencil stands for the area its triangles share with it
///   (cloth_model.hpp, cover_faces_with_bending), so the cloth's free borders bend too.
///   tests/sim/test_energies.cpp checks the sampled and the relaxed cylinder.
/// - Contact penalty against a plane (n, c) at thickness δ (the tangent plane at the closest
///   obstacle point; ClothSimulator's body contact), of the depth p = δ − n·(x − c): 0 for
///   p ≤ 0, k·p³/(6w) on [0, w] and k·(p²/2 − w·p/2 + w²/6) beyond: twice continuously
///   differentiable, so the stiffness ramps from 0 to k over the first w of depth instead of
///   jumping to k the moment a vertex touches the band. (A jump makes one Newton step a
///   discontinuous function of the state: a vertex a hair inside the band is held, one a hair
///   outside is not, and the drape stops being a smooth function of the body.) w = 0 gives the
///   plain quadratic ½·k·p².
#include <Eigen/Core>

namespace vfit::sim {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector12d = Eigen::Matrix<double, 12, 1>;
using Matrix12d = Eigen::Matrix<double, 12, 12>;

/// Spring energies take an optional stiffening: beyond a stretch of `limit` (a fraction of the
/// rest length) the stiffness grows by k2, E += ½·k2·(|xi − xj| − (1 + limit)·L)², a biphasic
/// law that mimics the steep rise of measured fabric stretch curves (Wang et al. 2011); and a
/// compressed spring (|xi − xj| < L) has stiffness `compression`·k: woven and knitted fabrics
/// buckle rather than shorten, so their in-plane compressive stiffness is far below the tensile.
/// Beyond a compressive strain of `jamming` (a fraction of L) the tensile stiffness returns,
/// E += ½·(1 − compression)·k·(|xi − xj| − (1 − jamming)·L)²: a knit's loops shorten easily
/// until they jam (jamming = 1, the default, never: the soft compression holds to zero length).
double spring_energy(const Eigen::Vector3d& xi, const Eigen::Vector3d& xj, double rest, double k, double k2 = 0,
                     double limit = 0, double compression = 1, double jamming = 1);
/// dE/d(xi, xj), stacked.
Vector6d spring_gradient(const Eigen::Vector3d& xi, const Eigen::Vector3d& xj, double rest, double k, double k2 = 0,
                         double limit = 0, double compression = 1, double jamming = 1);
/// d²E/d(xi, xj)², optionally projected to positive semi-definite.
Matrix6d spring_hessian(const Eigen::Vector3d& xi, const Eigen::Vector3d& xj, double rest, double k, bool project,
                        double k2 = 0, double limit = 0, double compression = 1, double jamming = 1);
/// The 3×3 block H such that the spring Hessian is [H −H; −H H]. With `bound_compression` a
/// compressed spring near its rest length keeps the tensile k along its axis, blending down to
/// the true compression·k at compression_bound_strain (an upper bound of its stiffness where a
/// step may carry it into tension, for the one-Newton-step integrator; see the file comment).
/// (3 %: measured on the main job's 5 cm drapes with both fabrics at 0.001, the tensile k over
/// all compressions left 2 of the 33 dress M drapes creeping at 1.5 mm/s after 20 s; 1 % gave a
/// noisier T-shirt, slider nudge 0.75 / 6.1 mm mean / max against 0.59 / 3.5 mm at 3 %.)
inline constexpr double compression_bound_strain = 0.03;
Eigen::Matrix3d spring_hessian_block(const Eigen::Vector3d& xi, const Eigen::Vector3d& xj, double rest, double k,
                                     bool project, double k2 = 0, double limit = 0, double compression = 1,
                                     bool bound_compression = false, double jamming = 1);

/// Quadratic-bending weights of an edge stencil from rest positions (2D material space or 3D):
/// returns K (length 4) scaled so that E = ½ · |Σ K_i x_i|² already includes B/c·3/(A0+A1)
/// (the stencil standing for (A0 + A1)/3; cover_faces_with_bending rescales it to its share).
inline constexpr double bending_calibration = 3.23;
Eigen::Vector4d bending_weights(const Eigen::Vector3d& x0, const Eigen::Vector3d& x1, const Eigen::Vector3d& x2,
                                const Eigen::Vector3d& x3, double bending_stiffness);
double bending_energy(const Eigen::Matrix<double, 4, 3>& X, const Eigen::Vector4d& K);
Vector12d bending_gradient(const Eigen::Matrix<double, 4, 3>& X, const Eigen::Vector4d& K);
Matrix12d bending_hessian(const Eigen::Vector4d& K);

double contact_energy(const Eigen::Vector3d& x, const Eigen::Vector3d& n, const Eigen::Vector3d& c, double thickness,
                      double k, double ramp = 0);
Eigen::Vector3d contact_gradient(const Eigen::Vector3d& x, const Eigen::Vector3d& n, const Eigen::Vector3d& c,
                                 double thickness, double k, double ramp = 0);
Eigen::Matrix3d contact_hessian(const Eigen::Vector3d& x, const Eigen::Vector3d& n, const Eigen::Vector3d& c,
                                double thickness, double k, double ramp = 0);
/// Cloth self-contact (self_contact.hpp; Bridson, Fedkiw & Anderson 2002, section 7.1, as an
/// implicit penalty) between two points of the cloth whose separation is r = Σ_k c_k x_k over four
/// vertices (X rows; coefficients c and unit normal n along r frozen for the step): the contact
/// penalty above applied to r against the plane through the origin,
/// E = contact_energy(r, n, 0, thickness, k, ramp). Gradient and Hessian by the chain rule with
/// ∂r/∂x_k = c_k·I.
double self_contact_energy(const Eigen::Matrix<double, 4, 3>& X, const Eigen::Vector4d& c, const Eigen::Vector3d& n,
                           double thickness, double k, double ramp = 0);
Vector12d self_contact_gradient(const Eigen::Matrix<double, 4, 3>& X, const Eigen::Vector4d& c, const Eigen::Vector3d& n,
                                double thickness, double k, double ramp = 0);
Matrix12d self_contact_hessian(const Eigen::Matrix<double, 4, 3>& X, const Eigen::Vector4d& c, const Eigen::Vector3d& n,
                               double thickness, double k, double ramp = 0);

/// The penalty as a function of the depth p into the band alone: energy (J), normal force
/// magnitude dE/dp (N, also for friction) and stiffness d²E/dp² (N/m).
double contact_penalty(double depth, double k, double ramp = 0);
double contact_force(double depth, double k, double ramp = 0);
double contact_stiffness(double depth, double k, double ramp = 0);

}  // namespace vfit::sim
