#include "vfit/sim/cloth_sim.hpp"
#include "vfit/sim/drape_coefficient.hpp"
#include "vfit/sim/scene.hpp"
#include "vfit/sim/sim_loop.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace vfit;
using namespace vfit::sim;

namespace {
struct CusickResult {
  double dc = 0;
  int nodes = 0;           ///< folds round the rim (drape_nodes)
  Eigen::VectorXd strain;  ///< per spring, (l − L)/L at rest
  int springs_along_z = 0, springs_along_x = 0;  ///< springs whose rest edge is within 10° of z / x
  double mean_k_along_z = 0, mean_k_along_x = 0;  ///< N/m
};

/// Runs a Cusick scene with everything (rest shape, start, grain, gravity, support) rotated by
/// `R` about the origin, then reads DC in the scene's own frame: the shadow along gravity.
/// `rest_R` additionally rotates the rest shape alone (the cloth's material frame: a cloth
/// whose rest shape lies in x–y but starts horizontal).
CusickResult run_cusick(const std::string& scene_name, const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity(),
                        const Eigen::Matrix3d& rest_R = Eigen::Matrix3d::Identity(), double compression = -1) {
  Scene s = load_scene(std::filesystem::path(VFIT_SOURCE_DIR) / "sim/scenes" / scene_name);
  if (compression > 0) s.fabric.compression = compression;
  const RowMatrixX3d rest = s.rest * (R * rest_R).transpose(), start = s.start * R.transpose();
  const RowMatrixX3d grain = s.grain * (R * rest_R).transpose();
  TriMesh support = make_cylinder(Eigen::Vector3d(0, 0.5, 0), 0.09, 0.5);
  support.V = support.V * R.transpose();
  const MeshCollider collider(support);
  SimOptions o = s.options;
  o.gravity = R * o.gravity;
  ClothModel model = make_cloth_model(rest, s.faces, grain, s.fabric);
  CusickResult out;
  for (const Spring& sp : model.springs) {
    const Eigen::Vector3d d = (s.rest.row(sp.i) - s.rest.row(sp.j)).transpose();
    const double c10 = std::cos(10 * M_PI / 180) * d.norm();
    if (std::abs(d.z()) > c10) out.mean_k_along_z += (sp.k - out.mean_k_along_z) / ++out.springs_along_z;
    if (std::abs(d.x()) > c10) out.mean_k_along_x += (sp.k - out.mean_k_along_x) / ++out.springs_along_x;
  }
  ClothSimulator sim(std::move(model), start, {&collider}, o);
  for (int p : s.pinned) sim.pin(p);
  run_to_rest(sim, s.rule);
  // Back to the scene's frame (x–z shadow), so the rotated runs are compared in one frame.
  const RowMatrixX3d X = sim.positions() * R;
  out.strain.resize(static_cast<Eigen::Index>(sim.model().springs.size()));
  for (size_t e = 0; e < sim.model().springs.size(); ++e) {
    const Spring& sp = sim.model().springs[e];
    out.strain(static_cast<Eigen::Index>(e)) = (X.row(sp.i) - X.row(sp.j)).norm() / sp.rest - 1;
  }
  out.dc = drape_coefficient(TriMesh{X, s.faces});
  out.nodes = drape_nodes(TriMesh{X, s.faces});
  std::printf("[ cusick   ] %s: drape coefficient %.1f %%, %d nodes, max strain %.2f %%\n", scene_name.c_str(), 100 * out.dc,
              out.nodes, 100 * out.strain.maxCoeff());
  return out;
}
double scene_dc(const std::string& scene_name) { return run_cusick(scene_name).dc; }
}  // namespace

// ISO 9073-9 / BS 5058 (shared/REFERENCE.md): DC from 0 (limp) to 1 (stiff); knits drape lower than
// shirting wovens; the test has low repeatability, so bands, not values.
TEST(Cusick, KnitDrapesBelowWovenWithinPlausibleBands) {
  const double knit = scene_dc("cusick_knit.json"), woven = scene_dc("cusick_woven.json");
  EXPECT_LT(knit, woven);
  EXPECT_GT(knit, 0.15);
  EXPECT_LT(knit, 0.80);
  EXPECT_GT(woven, 0.35);
  EXPECT_LT(woven, 0.95);
}

// Folds: a specimen that cannot shorten in-plane (the knit with its compressive stiffness equal to
// its tension) must buckle into nodes round the rim, as real fabric does (commonly 4–10 in a
// 30 cm Cusick test); measured 7 at the scene's 12 mm edges, 8 at 6 mm (bench_cusick). No folds
// (a cloth that hangs as a smooth cone, or stays flat) or a rim crumpled into many tiny ones would
// mean the bending, the gravity or the contact is wrong. (The shipped knit's soft compression, 0.1 %,
// lets the rim shorten instead: 0 nodes, README "Cusick".)
TEST(Cusick, ASpecimenThatCannotShortenInPlaneFoldsIntoNodes) {
  const CusickResult r = run_cusick("cusick_knit.json", Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Identity(), 1.0);
  EXPECT_GE(r.nodes, 4);
  EXPECT_LE(r.nodes, 12);
  EXPECT_GT(r.dc, 0.3);
  EXPECT_LT(r.dc, 0.9);
}

// The material frame: the springs of a cloth depend on its rest shape and grain only, not on
// the plane the rest shape lies in or on the scene's orientation. A cloth lying in x–z must
// have as stiff edges along z as along x (an earlier bug read the grain angle from the rest
// edge's x and y, giving z-edges zero stiffness: 137 % strain in the sphere scene).
// The knit with its soft compression ending where its loops jam (cotton_jersey_jamming: the
// tensile stiffness back beyond 20 % compressive strain) cannot shorten its rim in-plane, so it
// folds: nodes round the rim, a DC above the plain knit's (measured at 12 mm: 31.9 % with 7
// nodes, the plain knit 23.2 % with none) and below the woven's.
TEST(Cusick, AKnitWhoseLoopsJamFoldsIntoNodes) {
  const CusickResult jam = run_cusick("cusick_knit_jamming.json"), knit = run_cusick("cusick_knit.json");
  EXPECT_GE(jam.nodes, 4);
  EXPECT_LE(jam.nodes, 12);
  EXPECT_GT(jam.dc, knit.dc + 0.03);
  EXPECT_LT(jam.dc, 0.6);
}

TEST(Cusick, SameDrapeWhateverPlaneOrOrientationTheClothLiesIn) {
  const CusickResult xz = run_cusick("cusick_knit.json");
  ASSERT_GT(xz.springs_along_z, 20);
  ASSERT_GT(xz.springs_along_x, 20);
  // Warp along z: those edges are stiffer than the weft edges along x (140 vs 90 N/m), not zero.
  const Fabric knit = load_fabric("cotton_jersey");
  EXPECT_NEAR(xz.mean_k_along_z / xz.mean_k_along_x, knit.stretch_warp / knit.stretch_weft, 0.25);
  EXPECT_LT(xz.strain.maxCoeff(), 0.10);
  // Rest shape in x–y (as garment panels are), started horizontal.
  const Eigen::Matrix3d to_xy = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const CusickResult xy = run_cusick("cusick_knit.json", Eigen::Matrix3d::Identity(), to_xy);
  // The whole scene turned 30° about the vertical.
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const CusickResult turned = run_cusick("cusick_knit.json", turn);
  for (const CusickResult* r : {&xy, &turned}) {
    EXPECT_NEAR(r->dc, xz.dc, 0.01);
    ASSERT_EQ(r->strain.size(), xz.strain.size());
    EXPECT_LT((r->strain - xz.strain).cwiseAbs().maxCoeff(), 0.002);
  }
}

TEST(Cusick, ShadowOfAFlatDiscIsItsArea) {
  RowMatrixX3d V;
  RowMatrixX3i F;
  make_disc(0.15, 0.02, V, F);
  EXPECT_NEAR(shadow_area(TriMesh{V, F}), M_PI * 0.15 * 0.15, 0.01 * M_PI * 0.15 * 0.15);
  // A specimen that stays flat has DC 1; one that falls straight down (its shadow the support's) 0.
  EXPECT_NEAR(drape_coefficient(TriMesh{V, F}), 1.0, 0.01);
  RowMatrixX3d D;
  RowMatrixX3i G;
  make_disc(0.09, 0.01, D, G);
  EXPECT_NEAR(drape_coefficient(TriMesh{D, G}), 0.0, 0.01);
  // Tilting the flat disc by 60° about x halves its shadow's extent along z: DC of an ellipse.
  const double c = std::cos(M_PI / 3), sn = std::sin(M_PI / 3);
  RowMatrixX3d T = V;
  T.col(1) = sn * V.col(2);
  T.col(2) = c * V.col(2);
  const double a = M_PI * 0.15 * 0.15 * c, a0 = M_PI * 0.09 * 0.09;
  EXPECT_NEAR(drape_coefficient(TriMesh{T, F}), (a - a0) / (M_PI * 0.15 * 0.15 - a0), 0.01);
}

// Nodes: a specimen whose rim rises and falls k times round the circle has k folds; a flat disc
// or a uniformly hanging one has none; a ripple under the prominence does not count.
TEST(Cusick, NodesCountTheFoldsRoundTheRim) {
  RowMatrixX3d V;
  RowMatrixX3i F;
  make_disc(0.15, 0.01, V, F);
  EXPECT_EQ(drape_nodes(TriMesh{V, F}), 0);
  for (int k : {4, 6, 9}) {
    for (double amplitude : {0.02, 0.002}) {
      // Squeeze the annulus beyond the support radially by a profile with k lobes.
      RowMatrixX3d W = V;
      for (Eigen::Index i = 0; i < V.rows(); ++i) {
        const double r = std::hypot(V(i, 0), V(i, 2));
        if (r <= 0.09) continue;
        const double t = std::atan2(V(i, 2), V(i, 0));
        const double scale = (0.09 + (r - 0.09) * (0.6 + amplitude / 0.06 * std::cos(k * t + 0.3))) / r;
        W(i, 0) *= scale;
        W(i, 2) *= scale;
        W(i, 1) -= (r - 0.09);  // hanging
      }
      EXPECT_EQ(drape_nodes(TriMesh{W, F}), amplitude > 0.01 ? k : 0) << k << " lobes of " << amplitude << " m";
    }
  }
}
