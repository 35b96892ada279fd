#include "vfit/sim/cloth_sim.hpp"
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
/// Area (m²) of the vertical shadow of a mesh: the union of its triangles projected on the x–z
/// plane, rasterised at 1 mm.
double shadow_area(const TriMesh& m) {
  constexpr double res = 0.001, half = 0.2;
  const int n = static_cast<int>(2 * half / res);
  std::vector<char> grid(static_cast<size_t>(n) * n, 0);
  for (int f = 0; f < m.num_faces(); ++f) {
    Eigen::Vector2d p[3];
    for (int k = 0; k < 3; ++k) p[k] = {m.V(m.F(f, k), 0), m.V(m.F(f, k), 2)};
    const double den = (p[1] - p[2]).y() * (p[0] - p[2]).x() + (p[2] - p[1]).x() * (p[0] - p[2]).y();
    if (std::abs(den) < 1e-16) continue;
    const Eigen::Vector2d lo = p[0].cwiseMin(p[1]).cwiseMin(p[2]), hi = p[0].cwiseMax(p[1]).cwiseMax(p[2]);
    for (int ix = std::max(0, int((lo.x() + half) / res)); ix <= std::min(n - 1, int((hi.x() + half) / res)); ++ix)
      for (int iz = std::max(0, int((lo.y() + half) / res)); iz <= std::min(n - 1, int((hi.y() + half) / res)); ++iz) {
        const Eigen::Vector2d q((ix + 0.5) * res - half, (iz + 0.5) * res - half);
        const double a = ((p[1] - p[2]).y() * (q - p[2]).x() + (p[2] - p[1]).x() * (q - p[2]).y()) / den;
        const double b = ((p[2] - p[0]).y() * (q - p[2]).x() + (p[0] - p[2]).x() * (q - p[2]).y()) / den;
        if (a >= 0 && b >= 0 && a + b <= 1) grid[static_cast<size_t>(ix) * n + iz] = 1;
      }
  }
  double count = 0;
  for (char c : grid) count += c;
  return count * res * res;
}

struct CusickResult {
  double dc = 0;
  Eigen::VectorXd strain;  ///< per spring, (l − L)/L at rest
  int springs_along_z = 0, springs_along_x = 0;  ///< springs whose rest edge is within 10° of z / x
  double mean_k_along_z = 0, mean_k_along_x = 0;  ///< N/m
};

/// Runs a Cusick scene with everything (rest shape, start, grain, gravity, support) rotated by
/// `R` about the origin, then reads DC in the scene's own frame: the shadow along gravity.
/// `rest_R` additionally rotates the rest shape alone (the cloth's material frame: a cloth
/// whose rest shape lies in x–y but starts horizontal).
CusickResult run_cusick(const std::string& scene_name, const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity(),
                        const Eigen::Matrix3d& rest_R = Eigen::Matrix3d::Identity()) {
  Scene s = load_scene(std::filesystem::path(VFIT_SOURCE_DIR) / "sim/scenes" / scene_name);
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
  const double a_disc = M_PI * 0.09 * 0.09, a_specimen = M_PI * 0.15 * 0.15;
  out.dc = (shadow_area(TriMesh{X, s.faces}) - a_disc) / (a_specimen - a_disc);
  std::printf("[ cusick   ] %s: drape coefficient %.1f %%, max strain %.2f %%\n", scene_name.c_str(), 100 * out.dc,
              100 * out.strain.maxCoeff());
  return out;
}
double drape_coefficient(const std::string& scene_name) { return run_cusick(scene_name).dc; }
}  // namespace

// ISO 9073-9 / BS 5058 (shared/REFERENCE.md): DC from 0 (limp) to 1 (stiff); knits drape lower than
// shirting wovens; the test has low repeatability, so bands, not values.
TEST(Cusick, KnitDrapesBelowWovenWithinPlausibleBands) {
  const double knit = drape_coefficient("cusick_knit.json"), woven = drape_coefficient("cusick_woven.json");
  EXPECT_LT(knit, woven);
  EXPECT_GT(knit, 0.15);
  EXPECT_LT(knit, 0.80);
  EXPECT_GT(woven, 0.35);
  EXPECT_LT(woven, 0.95);
}

// The material frame: the springs of a cloth depend on its rest shape and grain only, not on
// the plane the rest shape lies in or on the scene's orientation. A cloth lying in x–z must
// have as stiff edges along z as along x (an earlier bug read the grain angle from the rest
// edge's x and y, giving z-edges zero stiffness: 137 % strain in the sphere scene).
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
}
