#include "vfit/core/points_under_cloth.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace vfit;

namespace {
/// A 9 × 9 grid of body vertices on z = 0, 1 cm apart, centred on the origin, with its 4-neighbour
/// adjacency, and a cloth of one large triangle over it at height z.
struct Grid {
  RowMatrixX3d B, N;
  std::vector<std::vector<int>> adj;
  RowMatrixX3d Y;
  RowMatrixX3i F{1, 3};
  explicit Grid(double z, Eigen::Vector3d normal = Eigen::Vector3d::UnitZ()) {
    const int n = 9;
    B.resize(n * n, 3);
    N.resize(n * n, 3);
    adj.resize(n * n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const int v = i * n + j;
        B.row(v) << 0.01 * (i - 4), 0.01 * (j - 4), 0;
        N.row(v) = normal.normalized().transpose();
        if (i > 0) adj[v].push_back(v - n);
        if (i < n - 1) adj[v].push_back(v + n);
        if (j > 0) adj[v].push_back(v - 1);
        if (j < n - 1) adj[v].push_back(v + 1);
      }
    Y.resize(3, 3);
    Y << -0.1, -0.1, z, 0.105, -0.1, z, -0.1, 0.105, z;
    F << 0, 1, 2;
  }
  std::vector<PointUnderCloth> find(const PointsUnderClothOptions& o = {}) const {
    // Seeds: the body vertex nearest each cloth corner (the grid's corners).
    std::vector<int> seeds(3);
    for (int k = 0; k < 3; ++k) {
      Eigen::Index best = 0;
      (B.rowwise() - Y.row(k)).rowwise().squaredNorm().minCoeff(&best);
      seeds[k] = static_cast<int>(best);
    }
    return points_under_cloth(Y, F, {0}, B, N, adj, seeds, 3, o);
  }
  /// Body vertices whose (x, y) lie under the triangle: x + y < 5 mm (its hypotenuse passes between grid vertices).
  int under() const {
    int c = 0;
    for (int v = 0; v < B.rows(); ++v) c += B(v, 0) + B(v, 1) < 0.005;
    return c;
  }
};
}  // namespace

TEST(PointsUnderCloth, ReportsEveryBodyVertexTheClothIsTooCloseAbove) {
  const Grid g(0.001);
  const auto found = g.find();
  EXPECT_EQ(static_cast<int>(found.size()), g.under()) << "the flood from one corner reaches the whole face";
  for (const auto& p : found) {
    EXPECT_NEAR(p.height, 0.001, 1e-12);
    EXPECT_EQ(p.face, 0);
    // The weights make the point straight above the body vertex.
    const Eigen::Vector3d h = p.weights[0] * g.Y.row(0) + p.weights[1] * g.Y.row(1) + p.weights[2] * g.Y.row(2);
    EXPECT_NEAR((h - g.B.row(p.body_vertex).transpose() - Eigen::Vector3d(0, 0, 0.001)).norm(), 0, 1e-12);
    EXPECT_GE(p.weights.minCoeff(), 0);
  }
}

TEST(PointsUnderCloth, ClothFarEnoughAboveOrFarBehindIsNotReported) {
  EXPECT_TRUE(Grid(0.002).find().empty()) << "2 mm above, clearance 1.5 mm";
  EXPECT_TRUE(Grid(-0.02).find().empty()) << "2 cm behind, depth 1 cm";
  PointsUnderClothOptions wide;
  wide.clearance = 0.0025;
  EXPECT_FALSE(Grid(0.002).find(wide).empty());
}

TEST(PointsUnderCloth, ABodyVertexThroughTheClothHasANegativeHeight) {
  const Grid g(-0.005);
  const auto found = g.find();
  ASSERT_EQ(static_cast<int>(found.size()), g.under());
  for (const auto& p : found) EXPECT_NEAR(p.height, -0.005, 1e-12);
}

TEST(PointsUnderCloth, HeightIsMeasuredAlongTheBodyNormal) {
  // Normals tilted 45° towards +x: the line from a body vertex meets the plane z = 1 mm after √2 mm.
  const Grid g(0.001, Eigen::Vector3d(1, 0, 1));
  const auto found = g.find();
  ASSERT_FALSE(found.empty());
  for (const auto& p : found) EXPECT_NEAR(p.height, 0.001 * std::sqrt(2.0), 1e-12);
  // Seen nearly edge-on (|n_b·n_t| below min_cosine) the face is not reported.
  EXPECT_TRUE(Grid(0.0001, Eigen::Vector3d(1, 0, 0.1)).find().empty());
}
