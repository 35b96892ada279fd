#pragma once
/// \file cloth_stepper.hpp
/// What the drape driver and the run-to-rest loop need from a cloth time integrator. Two
/// implementations: ClothSimulator (Baraff–Witkin Newton step, cloth_sim.hpp) and
/// ProjectiveClothSimulator (local/global implicit Euler, projective_sim.hpp).
#include "vfit/sim/cloth_model.hpp"

#include <utility>

namespace vfit::sim {

/// Wall-time split of the work so far, seconds.
struct SimTimers {
  double assembly = 0, factorization = 0, solve = 0, collision = 0;
};

class ClothStepper {
public:
  virtual ~ClothStepper() = default;
  /// Advances by one step; returns the step length taken, s.
  virtual double step() = 0;
  virtual void pin(int vertex) = 0;
  virtual void set_gravity_scale(double s) = 0;
  virtual void set_stitch_scale(double s) = 0;
  /// Replaces the state (positions m, velocities m/s, clock s): a drape continues on the sewn
  /// model (sewn_model.hpp) from where the sewing stepper stopped.
  void set_state(const RowMatrixX3d& x, const RowMatrixX3d& v, double time);

  virtual const RowMatrixX3d& positions() const = 0;
  virtual const RowMatrixX3d& velocities() const = 0;
  virtual const ClothModel& model() const = 0;
  virtual double time() const = 0;
  virtual int steps() const = 0;
  virtual int rollbacks() const = 0;
  virtual const SimTimers& timers() const = 0;

  double max_speed() const;             ///< m/s
  /// The speed that a fraction q of the vertices do not exceed (q = 0.99: all but 1 %), m/s.
  double speed_quantile(double q) const;
  double max_stitch_gap() const;        ///< m
  /// Largest and mean stretch max(0, l − L)/L over springs (compression is buckling, not strain).
  std::pair<double, double> strain() const;
  /// Compression of the stretch and shear springs: the largest and the mean compressive strain
  /// (1 − l/L where l < L, else 0), fractions.
  std::pair<double, double> compression() const;

protected:
  /// Write access to the state, for set_state.
  virtual RowMatrixX3d& state_positions() = 0;
  virtual RowMatrixX3d& state_velocities() = 0;
  virtual double& state_time() = 0;
};

}  // namespace vfit::sim
