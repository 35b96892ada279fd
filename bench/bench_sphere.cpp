// The cloth-on-sphere validation scene (the common cloth benchmark, e.g. Bridson et al. 2002;
// Li et al. 2020): a 1 m × 1 m sheet of N × N vertices on a regular grid, flat at y = 0.4 m
// over a sphere of radius 0.3 m at the origin, 0.2 kg/m², springs of 1000 N/m per link (axis and
// diagonal; `--shear`),
// friction 0.5, 3 s simulated with the Newton integrator (one thread). Prints the lowest point,
// the centre-of-mass height, the largest edge strain, the vertices inside the sphere (exact
// distance to the analytic sphere), the wall time and its split (assembly, factorisation,
// solves, collision). Figures are printed, never asserted. `--integrator projective` runs the
// same scene with the local/global integrator (projective_sim.hpp) for comparison.
//
// `--reference-dt S` first runs the scene with the direct solve at steps of S (small: the
// converged trajectory) and reports how far the measured run's sheet is from it, every vertex
// compared at each half second (positions interpolated linearly between steps): the mean over the
// vertices at 3 s, the largest of those means over the half seconds, and the largest vertex
// distance at 3 s. It is how a step size is chosen by accuracy, not only by stability.
//
//   build/bench/bench_sphere [--n 64 128] [--dt S] [--solver cholmod|simplicial|pcg|lagged]
//                            [--integrator newton|projective] [--iterations N] [--reference-dt S]
//                            [--bending-solve direct|preconditioned|majorant] [--shear N/m] [--worst N]
#include "vfit/core/blas_threads.hpp"
#include "vfit/sim/cloth_sim.hpp"
#include "vfit/sim/projective_sim.hpp"
#include "vfit/sim/sim_loop.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <vector>

using namespace vfit;
using namespace vfit::sim;

namespace {
/// The sheet at every multiple of `every` seconds up to `duration`, interpolated linearly
/// between the steps around each instant; filled from a run_to_rest frame callback.
struct Snapshots {
  double every = 0.5;
  std::vector<RowMatrixX3d> at;
  RowMatrixX3d previous;
  double previous_time = 0;
  void start(const ClothStepper& sim) {
    previous = sim.positions();
    previous_time = sim.time();
  }
  void after_step(const ClothStepper& sim) {
    for (;;) {
      const double t = every * static_cast<double>(at.size() + 1);
      if (sim.time() < t - 1e-9) break;
      const double span = sim.time() - previous_time;
      const double a = span > 0 ? std::clamp((t - previous_time) / span, 0.0, 1.0) : 1.0;
      at.push_back((1 - a) * previous + a * sim.positions());
    }
    previous = sim.positions();
    previous_time = sim.time();
  }
};
/// Mean and largest vertex distance between two sheets, m.
std::pair<double, double> distance(const RowMatrixX3d& a, const RowMatrixX3d& b) {
  const Eigen::VectorXd d = (a - b).rowwise().norm();
  return {d.mean(), d.maxCoeff()};
}
}  // namespace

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
  std::vector<double> steps = {1.0 / 60};
  app.add_option("--dt", steps, "largest step, s (several: one run each, for a step-size study)")
      ->check(CLI::Range(1e-4, 0.5))
      ->capture_default_str();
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
  double friction = 0.5;
  app.add_option("--friction", friction, "Coulomb friction against the sphere (the scene's 0.5; 0 for comparisons)")
      ->check(CLI::Range(0.0, 2.0))
      ->capture_default_str();
  bool coulomb = false;
  app.add_flag("--coulomb-friction", coulomb, "Coulomb friction whatever the step (SimOptions::coulomb_friction; off: the drapes' damper)");
  // k_e = Y(θ)·A_e/L_e² (cloth_model.cpp), Y(45°) = (warp + weft)/4 + shear; a diagonal link has
  // A_e = L² and L_e² = 2L², so k_diag = (500 N/m + shear)/2: 1500 N/m makes it 1000 N/m like the
  // axis links (issue 13: "springs equivalent to 1000 N/m per link"); 100 gives 300 N/m.
  double shear = 1500;
  app.add_option("--shear", shear,
                 "the sheet's shear stiffness, N/m: 1500 gives every link, axis and diagonal, 1000 N/m; 100 (stops 36-40) "
                 "gives the diagonals 300 N/m")
      ->check(CLI::Range(0.0, 1e5))
      ->capture_default_str();
  int worst = 0;
  app.add_option("--worst", worst, "print where the N most strained links of each run sit (stderr)")->check(CLI::NonNegativeNumber);
  double reference_dt = 0;
  app.add_option("--reference-dt", reference_dt,
                 "also run the scene with the direct solve at steps of this size (s; e.g. 1/480) and report the distance of "
                 "each run's sheet from it (0: off)")
      ->check(CLI::Range(0.0, 0.5))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  set_blas_threads(1);
  const std::string solve = integrator == "projective" ? "projective, " + std::to_string(iterations) + " iterations" : solver == "cholmod" ? bending : solver;
  std::printf("| grid | solve | step s | vertices | lowest point m | centre of mass y m | max strain %%: all / axis links / p99 | mean speed at 3 s mm/s | inside sphere | steps (rolled back) | wall s | assembly / factorisation / solve / collision s |%s\n"
              "|---|---|---|---|---|---|---|---|---|---|---|---|%s\n",
              reference_dt > 0 ? " from the reference: mean at 3 s / largest mean over the half seconds / max at 3 s, mm |" : "",
              reference_dt > 0 ? "---|" : "");
  struct Run {
    RowMatrixX3d X;
    double wall = 0, strain = 0, axis_strain = 0, p99_strain = 0, mean_speed = 0;
    int steps = 0, rollbacks = 0;
    SimTimers timers;
  };
  // One run of the scene on an n×n grid at steps of `step` s with solve `bending` (the Newton
  // integrator) or the chosen integrator; `snaps` (optional) records the half seconds.
  auto run = [&](int n, double step, const std::string& bending_solve, bool use_chosen_integrator, Snapshots* snaps) {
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
    fab.shear = shear;
    fab.bending = 1e-6;
    fab.stretch_limit = 0.05;
    fab.stiffening = 0;
    SimOptions o;
    o.friction = friction;
    o.coulomb_friction = coulomb;
    o.damping = 0.5;
    o.dt = step;
    o.bending_solve = bending_solve_from_string(bending_solve);
    o.solver = !use_chosen_integrator   ? SolverKind::Cholmod
               : solver == "simplicial" ? SolverKind::CholmodSimplicial
               : solver == "pcg"        ? SolverKind::Pcg
               : solver == "lagged"     ? SolverKind::LaggedCholmod
                                        : SolverKind::Cholmod;
    RowMatrixX3d x0 = rest;
    x0.col(1).array() += 0.4;
    const SphereCollider sphere(Eigen::Vector3d::Zero(), 0.3);
    ClothModel model = make_cloth_model(rest, F, grain_field(rest, F, Eigen::Vector3d::UnitZ()), fab);
    std::unique_ptr<ClothStepper> stepper;
    if (use_chosen_integrator && integrator == "projective") {
      ProjectiveOptions po;
      po.dt = step;
      po.iterations = iterations;
      po.damping = o.damping;
      po.friction = o.friction;
      stepper = std::make_unique<ProjectiveClothSimulator>(std::move(model), x0, std::vector<const Collider*>{&sphere}, po);
    } else {
      stepper = std::make_unique<ClothSimulator>(std::move(model), x0, std::vector<const Collider*>{&sphere}, o);
    }
    ClothStepper& sim = *stepper;
    if (snaps) snaps->start(sim);
    const auto t0 = std::chrono::steady_clock::now();
    RestRule rule;
    rule.max_time = duration - 1e-9;
    rule.rest_speed = -1;
    const RunStats st = run_to_rest(sim, rule, [&](const ClothStepper& s) {
      if (snaps) snaps->after_step(s);
      return true;
    });
    Run r;
    r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.X = sim.positions();
    r.strain = sim.strain().first;
    // The axis links alone (rest length L; the diagonals are L·√2 and (500 N/m + shear)/2 per
    // link: they carry the sheet's shear as it wraps the sphere).
    // The 99th percentile over every link: the largest strains sit at the roots of the few folds
    // the sheet hangs in, and which folds form changes with the step size (README).
    std::vector<double> strains;
    for (const auto& sp : sim.model().springs) {
      const double e = std::max(0.0, ((sim.positions().row(sp.i) - sim.positions().row(sp.j)).norm() - sp.rest) / sp.rest);
      strains.push_back(e);
      if (sp.rest < 1.2 * L) r.axis_strain = std::max(r.axis_strain, e);
    }
    // --worst N: where the largest strains sit (grid row and column of both ends, position, height
    // above the sphere's surface, speed).
    if (worst > 0) {
      std::vector<std::pair<double, int>> order;
      for (size_t k = 0; k < strains.size(); ++k) order.push_back({strains[k], static_cast<int>(k)});
      const int shown = std::min<int>(worst, static_cast<int>(order.size()));
      std::partial_sort(order.begin(), order.begin() + shown, order.end(), std::greater<>());
      for (int q = 0; q < shown; ++q) {
        const auto& sp = sim.model().springs[order[q].second];
        const Eigen::RowVector3d a = sim.positions().row(sp.i), b = sim.positions().row(sp.j);
        std::fprintf(stderr, "  strain %.2f %% on link (%d,%d)-(%d,%d), rest %.1f mm, at (%.3f, %.3f, %.3f) m, %.1f / %.1f mm above the sphere, %.1f mm/s\n",
                     100 * order[q].first, sp.i / n, sp.i % n, sp.j / n, sp.j % n, 1000 * sp.rest, a.x(), a.y(), a.z(),
                     1000 * (a.norm() - 0.3), 1000 * (b.norm() - 0.3), 1000 * sim.velocities().row(sp.i).norm());
      }
    }
    std::nth_element(strains.begin(), strains.begin() + static_cast<long>(strains.size() * 99 / 100), strains.end());
    r.p99_strain = strains[strains.size() * 99 / 100];
    r.mean_speed = sim.velocities().rowwise().norm().mean();
    r.steps = st.steps;
    r.rollbacks = sim.rollbacks();
    r.timers = sim.timers();
    return r;
  };
  for (int n : sizes) {
    Snapshots reference;
    if (reference_dt > 0) run(n, reference_dt, "direct", false, &reference);
    for (double dt : steps) {
      Snapshots measured;
      const Run r = run(n, dt, bending, true, reference_dt > 0 ? &measured : nullptr);
      const RowMatrixX3d& X = r.X;
      int inside = 0;
      for (int i = 0; i < X.rows(); ++i) inside += X.row(i).norm() < 0.3;
      const SimTimers& t = r.timers;
      std::printf("| %d² | %s | %.4f | %d | %.4f | %.4f | %.2f / %.2f / %.2f | %.1f | %d | %d (%d) | %.2f | %.2f / %.2f / %.2f / %.2f |", n,
                  solve.c_str(), dt, n * n, X.col(1).minCoeff(), X.col(1).mean(), 100 * r.strain, 100 * r.axis_strain,
                  100 * r.p99_strain, 1000 * r.mean_speed, inside, r.steps, r.rollbacks, r.wall, t.assembly, t.factorization, t.solve,
                  t.collision);
      if (reference_dt > 0) {
        double worst_mean = 0;
        const size_t k = std::min(reference.at.size(), measured.at.size());
        for (size_t i = 0; i < k; ++i) worst_mean = std::max(worst_mean, distance(reference.at[i], measured.at[i]).first);
        const auto [mean, max] = distance(reference.at.empty() ? X : reference.at.back(), measured.at.empty() ? X : measured.at.back());
        std::printf(" %.1f / %.1f / %.1f |", 1000 * mean, 1000 * worst_mean, 1000 * max);
      }
      std::printf("\n");
      std::fflush(stdout);
    }
  }
  return 0;
}
