#pragma once
/// \file incline.hpp
/// Friction against Coulomb's law: a square of cloth released from rest on a plane tilted by θ,
/// friction μ, no mass damping. By Coulomb's law it stays put while tan θ ≤ μ, else its centroid
/// slides d = ½·g·(sin θ − μ·cos θ)·t² down the slope (`coulomb_slide`). `incline_slide` runs the
/// same scene with the simulator (ClothSimulator, the knit preset, the plane a MeshCollider), so
/// that bench_friction and tests/sim/test_cloth_sim.cpp compare the two at any step size and with
/// either friction model (SimOptions::coulomb_friction).
#include "vfit/sim/cloth_sim.hpp"

#include <Eigen/Core>

namespace vfit::sim {

struct InclineScene {
  double slope = 0.6;        ///< rad, θ
  Eigen::Vector3d downhill = Eigen::Vector3d::UnitX();  ///< horizontal unit vector the slope falls along
  double side = 0.06;        ///< m, the square's side
  double edge = 0.01;        ///< m, its mesh's edge length
  double duration = 1.0;     ///< s
  SimOptions options;        ///< the stepper (friction, dt, coulomb_friction, …); damping is set to 0
};

/// The distance (m) the square's centroid moves down the slope in `duration`, simulated.
double incline_slide(const InclineScene& scene);

/// Coulomb's distance for the same scene: ½·g·max(0, sin θ − μ·cos θ)·t², g = |options.gravity|.
double coulomb_slide(const InclineScene& scene);

}  // namespace vfit::sim
