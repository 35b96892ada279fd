// The cloth-on-sphere validation scene (the common cloth benchmark, e.g. Bridson et al. 2002;
// Li et al. 2020): a 1 m × 1 m sheet of N × N vertices on a regular grid, flat at y = 0.4 m
// over a sphere of radius 0.3 m at the origin, 0.2 kg/m², springs of 1000 N/m per axis link,
// friction 0.5, 3 s simulated with the Newton integrator (one thread). Prints the lowest point,
// the centre-of-mass height, the largest edge strain, the vertices inside the sphere (exact
// distance to the analytic sphere), the wall time and its split (assembly, factorisation,
// solves, collision). Figures are printed, never asserted. `--integrator projective` runs the
// same scene with the local/global integrator (projective_sim.hpp) for comparison.
//
//   build/bench/bench_sphere [--n 64 128] [--dt S] [--solver cholmod|simplicial|pcg|lagged]
//                            [--integrator newton|projective] [--iterations N]
#include "vfit/core/blas_threads.hpp"
#include "vfit/sim/cloth_sim.hpp"
#include "vfit/sim/projective_sim.hpp"
#include "vfit/sim/sim_loop.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <memory>

using namespace vfit;
using namespace vfit::sim;

int main(int argc, char** argv) {
  CLI::App app("Cloth on a sphere: 1 m sheet, N×N grid, 3 s (validation figures).");
  std::vector<int> sizes = {64, 128};
  double duration = 3.0;
  app.add_option("--n", sizes, "grid sizes (vertices per side)")->capture_default_str();
  app.add_option("--duration", duration, "simulated time, s")->capture_default_str();
  std::string solver = "cholmod";
  app.add_option("--solver", solver, "linear solver of the implicit steps")
      ->check(CLI::IsMember({"cholmod", "simplicial", "pcg", "lagged"}))
      ->capture_default_str();
  double dt = 1.0 / 60;
  app.add_option("--dt", dt, "largest step, s")->check(CLI::Range(1e-4, 0.5))->capture_default_str();
  std::string integrator = "newton";
  app.add_option("--integrator", integrator, "newton: implicit Euler, one Newton step per step (cloth_sim.hpp); projective: local/global (projective_sim.hpp)")
      ->check(CLI::IsMember({"newton", "projective"}))
      ->capture_default_str();
  int iterations = 20;
  app.add_option("--iterations", iterations, "local/global iterations per step (projective; --solver applies to newton only)")->capture_default_str();
  std::string bending = "direct";
  app.add_option("--bending-solve", bending,
                 "newton with cholmod (SimOptions::bending_solve): direct: the step's matrix factorised; preconditioned: CG on it "
                 "preconditioned by the factor of its sparser majorant (the same step); majorant: the majorant as the step's matrix")
      ->check(CLI::IsMember({"direct", "preconditioned", "majorant"}))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  set_blas_threads(1);
  const std::string solve = integrator == "projective" ? "projective, " + std::to_string(iterations) + " iterations" : solver == "cholmod" ? bending : solver;
  std::printf("| grid | solve | vertices | lowest point m | centre of mass y m | max strain %% | inside sphere | steps (rolled back) | wall s | assembly / factorisation / solve / collision s |\n"
              "|---|---|---|---|---|---|---|---|---|---|\n");
  for (int n : sizes) {
    const double L = 1.0 / (n - 1);
    RowMatrixX3d rest(n * n, 3);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) rest.row(i * n + j) << -0.5 + j * L, 0.0, -0.5 + i * L;
    RowMatrixX3i F(2 * (n - 1) * (n - 1), 3);
    int f = 0;
    for (int i = 0; i + 1 < n; ++i)
      for (int j = 0; j + 1 < n; ++j) {
        const int a = i * n + j, b = a + 1, c = a + n, d = c + 1;
        // Alternating diagonals, so the sheet has no preferred shear direction; normals +y.
        if ((i + j) % 2) {
          F.row(f++) << a, c, b;
          F.row(f++) << b, c, d;
        } else {
          F.row(f++) << a, c, d;
          F.row(f++) << a, d, b;
        }
      }
    // k_e = Y·A_e/L_e² (cloth_model.hpp): an axis link has A_e = L² (its two triangles), so
    // Y = 1000 N/m gives 1000 N/m per link, whatever the grid.
    Fabric fab;
    fab.density = 0.2;
    fab.stretch_warp = fab.stretch_weft = 1000;
    fab.shear = 100;
    fab.bending = 1e-6;
    fab.stretch_limit = 0.05;
    fab.stiffening = 0;
    SimOptions o;
    o.friction = 0.5;
    o.damping = 0.5;
    o.dt = dt;
    o.bending_solve = bending_solve_from_string(bending);
    o.solver = solver == "simplicial" ? SolverKind::CholmodSimplicial
               : solver == "pcg"      ? SolverKind::Pcg
               : solver == "lagged"   ? SolverKind::LaggedCholmod
                                      : SolverKind::Cholmod;
    RowMatrixX3d x0 = rest;
    x0.col(1).array() += 0.4;
    const SphereCollider sphere(Eigen::Vector3d::Zero(), 0.3);
    ClothModel model = make_cloth_model(rest, F, grain_field(rest, F, Eigen::Vector3d::UnitZ()), fab);
    std::unique_ptr<ClothStepper> stepper;
    if (integrator == "projective") {
      ProjectiveOptions po;
      po.dt = dt;
      po.iterations = iterations;
      po.damping = o.damping;
      po.friction = o.friction;
      stepper = std::make_unique<ProjectiveClothSimulator>(std::move(model), x0, std::vector<const Collider*>{&sphere}, po);
    } else {
      stepper = std::make_unique<ClothSimulator>(std::move(model), x0, std::vector<const Collider*>{&sphere}, o);
    }
    ClothStepper& sim = *stepper;
    const auto t0 = std::chrono::steady_clock::now();
    RestRule rule;
    rule.max_time = duration - 1e-9;
    rule.rest_speed = -1;
    const RunStats st = run_to_rest(sim, rule);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const RowMatrixX3d& X = sim.positions();
    int inside = 0;
    for (int i = 0; i < X.rows(); ++i) inside += X.row(i).norm() < 0.3;
    const SimTimers& t = sim.timers();
    std::printf("| %d² | %s | %d | %.4f | %.4f | %.2f | %d | %d (%d) | %.2f | %.2f / %.2f / %.2f / %.2f |\n", n, solve.c_str(), n * n,
                X.col(1).minCoeff(), X.col(1).mean(), 100 * sim.strain().first, inside, st.steps, sim.rollbacks(), wall,
                t.assembly, t.factorization, t.solve, t.collision);
    std::fflush(stdout);
  }
  return 0;
}
