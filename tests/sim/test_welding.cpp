#include "vfit/core/error.hpp"
#include "vfit/core/paths.hpp"
#include "vfit/sim/garment.hpp"
#include "vfit/sim/garment_upsampling.hpp"
#include "vfit/sim/sewn_model.hpp"

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include <map>
#include <numeric>
#include <set>

using namespace vfit;

TEST(Welding, MergesChainsOfPairsAndAveragesTheirPositions) {
  const sim::Welding w = sim::make_welding(5, {{0, 3}, {3, 4}});
  ASSERT_EQ(w.count, 3);
  EXPECT_EQ(w.of, (std::vector<int>{0, 1, 2, 0, 0}));
  RowMatrixX3d X(5, 3);
  X << 0, 0, 0, 1, 1, 1, 2, 2, 2, 3, 0, 0, 6, 0, 0;
  const RowMatrixX3d Y = w.weld(X);
  EXPECT_DOUBLE_EQ(Y(0, 0), 3.0);  // (0 + 3 + 6) / 3
  EXPECT_DOUBLE_EQ(Y(2, 1), 2.0);
  EXPECT_LT((RowMatrixX3d(w.weld_matrix() * X) - Y).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((RowMatrixX3d(w.unweld_matrix() * Y) - w.unweld(Y)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(w.unweld(Y).row(4), Y.row(0));
  EXPECT_THROW(sim::make_welding(3, {{0, 3}}), Error);
  EXPECT_THROW(w.weld(RowMatrixX3d::Zero(4, 3)), Error);
}

namespace {
/// Euler characteristic V − E + F and the number of connected components of a triangle mesh,
/// and whether every edge has one or two faces.
struct Topology {
  int euler = 0, components = 0, boundary_loops = 0;
  bool edge_manifold = true;
};
Topology topology(int nv, const RowMatrixX3i& F) {
  std::map<std::pair<int, int>, int> edges;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  Topology t;
  t.euler = nv - static_cast<int>(edges.size()) + static_cast<int>(F.rows());
  // Components of the mesh and of its boundary edges (union–find over each edge set).
  auto count = [&](bool boundary_only) {
    std::vector<int> parent(nv);
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int i) {
      while (parent[i] != i) i = parent[i] = parent[parent[i]];
      return i;
    };
    std::set<int> used;
    for (const auto& [e, n] : edges) {
      if (boundary_only && n != 1) continue;
      parent[find(e.first)] = find(e.second);
      used.insert(e.first);
      used.insert(e.second);
    }
    std::set<int> roots;
    for (int v : used) roots.insert(find(v));
    return static_cast<int>(roots.size());
  };
  t.components = count(false);
  t.boundary_loops = count(true);
  for (const auto& [e, n] : edges) t.edge_manifold = t.edge_manifold && n <= 2;
  return t;
}
}  // namespace

class WeldedGarment : public ::testing::TestWithParam<std::pair<std::string, std::string>> {};

// The welded garment is one surface with the garment's openings as its only boundary: a sphere
// with four holes (T-shirt: neck, hem, two cuffs; dress: neck, hem, two armholes), Euler
// characteristic 2 − 4 = −2, every edge in at most two triangles. The panels before welding are
// discs (χ = 1 each), so a seam left open or a vertex sewn twice would change the count.
TEST_P(WeldedGarment, IsOneSurfaceWithTheGarmentsOpeningsAsItsBoundary) {
  const auto [garment, size] = GetParam();
  for (double edge : {0.05, 0.0}) {
    const sim::Garment g = sim::make_garment(pattern_dir() / (std::string(garment) + ".json"), size, edge);
    const Topology panels = topology(static_cast<int>(g.rest.rows()), g.faces);
    EXPECT_EQ(panels.euler, static_cast<int>(g.pattern.panels.size()));
    const Topology w = topology(g.welded_vertices(), g.welded_faces);
    EXPECT_EQ(w.components, 1) << garment << " " << size << " at " << edge;
    EXPECT_EQ(w.boundary_loops, 4) << garment << " " << size << " at " << edge;
    EXPECT_EQ(w.euler, -2) << garment << " " << size << " at " << edge;
    EXPECT_TRUE(w.edge_manifold);
    EXPECT_LT(g.welded_vertices(), g.rest.rows());
    // A field given on the welded vertices survives unwelding and welding again.
    const RowMatrixX3d Y = RowMatrixX3d::Random(g.welded_vertices(), 3);
    EXPECT_LT((g.welding.weld(g.welding.unweld(Y)) - Y).cwiseAbs().maxCoeff(), 1e-15);
  }
}

// The sewn garment bends everywhere: its stencils (the panels' and those across the seams)
// stand for shares of their triangles that add up to the garment's whole rest area, each triangle
// counted once (cover_faces_with_bending) — a free border's triangles and the seams' included.
TEST_P(WeldedGarment, BendingStencilsCoverEveryTriangleOnce) {
  const auto [garment, size] = GetParam();
  const sim::Garment g = sim::make_garment(pattern_dir() / (std::string(garment) + ".json"), size, 0.05);
  const sim::ClothModel model = sim::make_cloth_model(g.rest, g.faces, g.grain, g.fabric, g.stitches, 1.0);
  const sim::SewnModel sewn = sim::sew_model(model, g.rest, g.fabric);
  const Eigen::VectorXd area = face_areas(g.rest, g.faces);
  double panels = 0, seams = 0;
  int across = 0;
  for (const auto& b : sewn.model.bends) {
    // The stencil's two triangles at rest: from the sewn faces that hold (v0, v1, v2) and (v0, v1, v3).
    double A = 0;
    for (int side = 0; side < 2; ++side)
      for (Eigen::Index f = 0; f < sewn.model.faces.rows(); ++f) {
        const auto row = sewn.model.faces.row(f);
        auto has = [&](int v) { return row(0) == v || row(1) == v || row(2) == v; };
        if (has(b.v[0]) && has(b.v[1]) && has(b.v[2 + side])) {
          A += area[f];
          break;
        }
      }
    (b.area_share > 1.0 + 1e-12 ? seams : panels) += b.area_share * A / 3;
    across += b.area_share > 1.0 + 1e-12;
  }
  EXPECT_GT(across, 0);  // the border's and the seams' neighbours get more than a third
  EXPECT_NEAR(panels + seams, area.sum(), 1e-9 * area.sum()) << garment << " " << size;
}

INSTANTIATE_TEST_SUITE_P(Shipped, WeldedGarment,
                         ::testing::Values(std::make_pair(std::string("tshirt"), std::string("XL")), std::make_pair(std::string("tshirt"), std::string("S")),
                                           std::make_pair(std::string("dress"), std::string("M")), std::make_pair(std::string("dress"), std::string("L"))),
                         [](const auto& info) { return std::string(info.param.first) + "_" + info.param.second; });

// Carrying a welded coarse garment to the welded fine one: convex rows (sums 1, weights ≥ 0), and
// the same result as unwelding the coarse positions, carrying them with the panel-wise map and
// welding the fine ones.
TEST(Welding, UpsamplingBetweenWeldedGarmentsIsConvexAndMatchesTheUnweldedMap) {
  const auto coarse = sim::make_garment(pattern_dir() / "dress.json", "M", 0.06);
  const auto fine = sim::make_garment(pattern_dir() / "dress.json", "M", 0.03);
  const auto W = sim::welded_upsampling_matrix(coarse, fine);
  ASSERT_EQ(W.rows(), fine.welded_vertices());
  ASSERT_EQ(W.cols(), coarse.welded_vertices());
  const Eigen::VectorXd sums = W * Eigen::VectorXd::Ones(W.cols());
  EXPECT_LT((sums.array() - 1).abs().maxCoeff(), 1e-12);
  EXPECT_GE(Eigen::MatrixXd(W).minCoeff(), 0.0);
  const RowMatrixX3d Yc = RowMatrixX3d::Random(coarse.welded_vertices(), 3);
  const RowMatrixX3d direct = W * Yc;
  const RowMatrixX3d via = fine.welding.weld(sim::upsample(sim::upsampling_matrix(coarse, fine), coarse.welding.unweld(Yc)));
  EXPECT_LT((direct - via).cwiseAbs().maxCoeff(), 1e-12);
}
