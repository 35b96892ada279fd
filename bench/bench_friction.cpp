// Friction against an independent number: a 6 cm knit square released from rest on a plane
// tilted by θ, friction μ. Coulomb's law: it stays put when tan θ ≤ μ, else its centroid slides
// d = ½·g·(sin θ − μ·cos θ)·t². The table gives the distance the simulator's square slid after
// t = 1 s at several step sizes (those of the scenes, 1/240–1/30 s, and the drapes' draping steps of
// 0.1 s), no mass damping, beside Coulomb's, with the default damper friction and with
// SimOptions::coulomb_friction. Figures are printed, never asserted.
//
//   build/bench/bench_friction [--mu 0.5] [--slopes 20 35 45] [--dt 0.00416667 0.0166667 0.0333333 0.1] [--duration 1]
#include "vfit/core/blas_threads.hpp"
#include "vfit/sim/cloth_sim.hpp"
#include "vfit/sim/fabric.hpp"
#include "vfit/sim/scene.hpp"

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <vector>

using namespace vfit;
using namespace vfit::sim;

namespace {
/// The distance (m) the square's centroid slid down a plane of slope `slope` (rad) in `duration` s.
double slide_on_incline(double slope, double mu, double dt, double duration, bool coulomb) {
  const Eigen::Vector3d downhill = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d axis = Eigen::Vector3d::UnitY().cross(downhill).normalized();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(slope, axis).toRotationMatrix();  // tilts +x down
  TriMesh plane;  // a 10 m square through the origin, rotated; the cloth stays on its upper side
  plane.V.resize(4, 3);
  plane.V << -5, 0, -5, 5, 0, -5, 5, 0, 5, -5, 0, 5;
  plane.F.resize(2, 3);
  plane.F << 0, 2, 1, 0, 3, 2;
  for (int i = 0; i < 4; ++i) plane.V.row(i) = (R * plane.V.row(i).transpose()).transpose();
  const MeshCollider collider(plane);
  RowMatrixX3d V;
  RowMatrixX3i F;
  make_rectangle(0.06, 0.06, 0.01, V, F);
  SimOptions o;
  o.damping = 0;
  o.dt = dt;
  o.friction = mu;
  o.coulomb_friction = coulomb;
  RowMatrixX3d x0(V.rows(), 3);
  for (int i = 0; i < V.rows(); ++i) x0.row(i) = (R * (V.row(i).transpose() + Eigen::Vector3d(0, 0.999 * o.thickness, 0))).transpose();
  ClothSimulator sim(make_cloth_model(V, F, grain_field(V, F, Eigen::Vector3d(0, 0, -1)), load_fabric("cotton_jersey")), x0,
                     {&collider}, o);
  while (sim.time() < duration - 1e-9) sim.step();
  return (sim.positions().colwise().mean() - x0.colwise().mean()).dot((R * downhill).transpose());
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Friction on an incline: the simulator's slide against Coulomb's law.");
  double mu = 0.5, duration = 1.0;
  std::vector<double> slopes = {20, 35, 45}, steps = {1.0 / 240, 1.0 / 60, 1.0 / 30, 0.1};
  app.add_option("--mu", mu, "Coulomb coefficient")->check(CLI::Range(0.0, 2.0))->capture_default_str();
  app.add_option("--slopes", slopes, "slopes, degrees")->check(CLI::Range(0.0, 80.0))->capture_default_str();
  app.add_option("--dt", steps, "step sizes, s")->check(CLI::Range(1e-4, 0.5))->capture_default_str();
  app.add_option("--duration", duration, "s")->check(CLI::Range(0.01, 10.0))->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  set_blas_threads(1);
  std::printf("| slope | friction | Coulomb: slides? | Coulomb's distance mm |");
  for (double dt : steps) std::printf(" simulated, %.4g s steps mm |", dt);
  std::printf("\n|---|---|---|---|");
  for (size_t k = 0; k < steps.size(); ++k) std::printf("---|");
  std::printf("\n");
  for (double deg : slopes) {
    const double th = deg * M_PI / 180, g = 9.81;
    const double a = std::max(0.0, g * (std::sin(th) - mu * std::cos(th)));
    for (bool coulomb : {false, true}) {
      std::printf("| %.0f° | %s | %s | %.1f |", deg, coulomb ? "Coulomb (--coulomb-friction)" : "damper (default)", a > 0 ? "yes" : "no",
                  1000 * 0.5 * a * duration * duration);
      for (double dt : steps) std::printf(" %.1f |", 1000 * slide_on_incline(th, mu, dt, duration, coulomb));
      std::printf("\n");
    }
    std::fflush(stdout);
  }
  return 0;
}
