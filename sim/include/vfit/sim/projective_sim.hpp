#pragma once
/// \file projective_sim.hpp
/// Local/global implicit Euler for mass-spring cloth (Liu, Bargteil, O'Brien & Kavan 2013,
/// "Fast simulation of mass-spring systems"; Bouaziz et al. 2014, projective dynamics). Each step
/// minimises the implicit-Euler objective
///
///     1/(2h²)·‖x − y‖²_M + Σ_springs ½·k·‖x_i − x_j − d_ij‖² + Σ_bends ½·‖Σ K x‖² + Σ_stitches ½·k·‖x_i − x_j‖²,
///     y = x_n + h·v_n/(1 + hα) + h²·g,
///
/// alternating a local step (d_ij = L·(x_i − x_j)/‖x_i − x_j‖, the spring's rest-length
/// projection) and a global step, the n×n SPD system (M/h² + L) X = M/h²·Y + J·D, the same for
/// the x, y and z columns. That matrix depends only on h and the stitch stiffness, so CHOLMOD
/// factorises it once per garment (again only when the stitch stiffness changes) and each
/// iteration costs a sparse product and three pairs of triangular solves.
///
/// Contacts: the vertices within reach of an obstacle at the start of the step are kept on the
/// outside of their contact plane (at the collision thickness; a deep penetration leaves at
/// `max_push_speed`) after every global step, with position-based Coulomb friction (the step's
/// tangential displacement shrinks by at most μ × the normal correction, Macklin et al. 2014),
/// so that the elastic forces see the contact response in the following iterations.
#include "vfit/sim/cloth_stepper.hpp"
#include "vfit/sim/collider.hpp"

#include <memory>
#include <vector>

namespace vfit::sim {

struct ProjectiveOptions {
  double dt = 1.0 / 30.0;                 ///< s
  int iterations = 20;                    ///< local/global iterations per step
  Eigen::Vector3d gravity{0, -9.81, 0};   ///< m/s²
  double damping = 4.0;                   ///< α, 1/s (mass damping)
  double thickness = 0.003;               ///< m, collision thickness
  double friction = 0.5;                  ///< Coulomb coefficient
  double max_push_speed = 0.3;            ///< m/s, fastest a penetrating vertex is pushed out
  double plane_radius = 0.02;             ///< m, a contact plane acts within this of its contact point
  double contact_reach = 0.02;            ///< m, vertices this close (plus their motion) get a contact plane
};

class ProjectiveClothSimulator : public ClothStepper {
public:
  ProjectiveClothSimulator(ClothModel model, const RowMatrixX3d& x0, std::vector<const Collider*> colliders,
                           const ProjectiveOptions& options = {});
  ~ProjectiveClothSimulator() override;

  double step() override;
  void pin(int vertex) override;
  void set_gravity_scale(double s) override { m_gravity_scale = s; }
  void set_stitch_scale(double s) override;

  const RowMatrixX3d& positions() const override { return m_x; }
  const RowMatrixX3d& velocities() const override { return m_v; }
  const ClothModel& model() const override { return m_model; }
  double time() const override { return m_time; }
  int steps() const override { return m_steps; }
  int rollbacks() const override { return 0; }
  const SimTimers& timers() const override { return m_timers; }
  int factorizations() const { return m_factorizations; }

private:
  RowMatrixX3d& state_positions() override { return m_x; }
  RowMatrixX3d& state_velocities() override { return m_v; }
  double& state_time() override { return m_time; }
  void refactor();
  ClothModel m_model;
  RowMatrixX3d m_x, m_v;
  std::vector<const Collider*> m_colliders;
  ProjectiveOptions m_opt;
  double m_gravity_scale = 1.0, m_stitch_scale = 1.0, m_factored_scale = -1.0;
  double m_time = 0;
  int m_steps = 0, m_factorizations = 0;
  std::vector<bool> m_pinned;
  RowMatrixX3d m_pin_target;
  SimTimers m_timers;
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace vfit::sim
