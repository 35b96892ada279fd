#include "vfit/sim/cloth_sim.hpp"
#include "vfit/sim/scene.hpp"
#include "vfit/sim/sim_loop.hpp"

#include <gtest/gtest.h>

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

/// Drape coefficient DC = (A_shadow − A_disc) / (A_specimen − A_disc) of a Cusick scene.
double drape_coefficient(const std::string& scene_name) {
  const Scene s = load_scene(std::filesystem::path(VFIT_SOURCE_DIR) / "sim/scenes" / scene_name);
  std::vector<const Collider*> colliders;
  for (const auto& o : s.obstacles) colliders.push_back(o.get());
  ClothSimulator sim(make_cloth_model(s.rest, s.faces, s.fabric), s.start, colliders, s.options);
  run_to_rest(sim, s.rule);
  const double a_disc = M_PI * 0.09 * 0.09, a_specimen = M_PI * 0.15 * 0.15;
  const double dc = (shadow_area(TriMesh{sim.positions(), s.faces}) - a_disc) / (a_specimen - a_disc);
  std::printf("[ cusick   ] %s: drape coefficient %.1f %%\n", scene_name.c_str(), 100 * dc);
  return dc;
}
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

TEST(Cusick, ShadowOfAFlatDiscIsItsArea) {
  RowMatrixX3d V;
  RowMatrixX3i F;
  make_disc(0.15, 0.02, V, F);
  EXPECT_NEAR(shadow_area(TriMesh{V, F}), M_PI * 0.15 * 0.15, 0.01 * M_PI * 0.15 * 0.15);
}
