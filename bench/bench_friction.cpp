// Friction against an independent number: a 6 cm knit square released from rest on a plane
// tilted by θ, friction μ. Coulomb's law: it stays put when tan θ ≤ μ, else its centroid slides
// d = ½·g·(sin θ − μ·cos θ)·t². The table gives the distance the simulator's square slid after
// t = 1 s at several step sizes (those of the scenes, 1/240–1/30 s, and the drapes' draping steps of
// 0.1 s), no mass damping, beside Coulomb's, with the default damper friction and with
// SimOptions::coulomb_friction. Figures are printed, never asserted.
//
//   build/bench/bench_friction [--mu 0.5] [--slopes 20 35 45] [--dt 0.00416667 0.0166667 0.0333333 0.1] [--duration 1]
#include "vfit/core/blas_threads.hpp"
#include "vfit/sim/incline.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

using namespace vfit;
using namespace vfit::sim;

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
    InclineScene scene;
    scene.slope = deg * M_PI / 180;
    scene.duration = duration;
    scene.options.friction = mu;
    const double coulomb_distance = coulomb_slide(scene);
    for (bool coulomb : {false, true}) {
      std::printf("| %.0f° | %s | %s | %.1f |", deg, coulomb ? "Coulomb (--coulomb-friction)" : "damper (default)",
                  coulomb_distance > 0 ? "yes" : "no", 1000 * coulomb_distance);
      scene.options.coulomb_friction = coulomb;
      for (double dt : steps) {
        scene.options.dt = dt;
        std::printf(" %.1f |", 1000 * incline_slide(scene));
      }
      std::printf("\n");
    }
    std::fflush(stdout);
  }
  return 0;
}
