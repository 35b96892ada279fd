#include "vfit/core/paths.hpp"
#include "vfit/sim/garment.hpp"
#include "vfit/sim/scene.hpp"
#include "vfit/sim/self_intersections.hpp"

#include <gtest/gtest.h>

using namespace vfit;

// Independent of the simulator: a flat sheet has none; two sheets crossing at right angles in one
// mesh cross along a line (pairs > 0), and none once moved apart; a sheet folded flat onto
// itself at 2 mm has none, and one fold pushed through the other layer has some.
TEST(SelfIntersections, CountsCrossingTrianglesAndNotNeighbours) {
  TriMesh a;
  sim::make_rectangle(0.2, 0.2, 0.02, a.V, a.F);  // x–z plane, y = 0
  a.V.rowwise() -= a.V.colwise().mean();
  EXPECT_EQ(sim::count_self_intersections(a), 0);
  // A second copy turned upright (y–z plane) through the first.
  TriMesh two;
  two.V.resize(2 * a.V.rows(), 3);
  two.F.resize(2 * a.F.rows(), 3);
  two.V.topRows(a.V.rows()) = a.V;
  for (Eigen::Index i = 0; i < a.V.rows(); ++i) two.V.row(a.V.rows() + i) << 0.0013, a.V(i, 0), a.V(i, 2);
  two.F.topRows(a.F.rows()) = a.F;
  two.F.bottomRows(a.F.rows()) = a.F.array() + static_cast<int>(a.V.rows());
  const int crossing = sim::count_self_intersections(two);
  EXPECT_GT(crossing, 10);
  two.V.bottomRows(a.V.rows()).col(0).array() += 0.5;  // apart
  EXPECT_EQ(sim::count_self_intersections(two), 0);
  // Folded: the half x > 0 mirrored over onto the other half, 2 mm above it.
  TriMesh fold = a;
  for (Eigen::Index i = 0; i < fold.V.rows(); ++i)
    if (fold.V(i, 0) > 0) fold.V.row(i) << -fold.V(i, 0), 0.002, fold.V(i, 2);
  // Only triangles that straddle the fold line are bent; away from it the layers are apart.
  EXPECT_EQ(sim::count_self_intersections(fold), 0);
  // Push one vertex of the upper layer, far from the fold, 5 mm down through the lower one.
  Eigen::Index far = 0;
  for (Eigen::Index i = 0; i < fold.V.rows(); ++i)
    if (fold.V(i, 1) > 0.001 && fold.V(i, 0) < fold.V(far, 0)) far = i;
  ASSERT_GT(fold.V(far, 1), 0.001);
  fold.V(far, 1) = -0.005;
  EXPECT_GT(sim::count_self_intersections(fold), 0);
}

// The welded shipped garments make valid surfaces for the count (their flat rest shapes overlap
// where panels lie on top of each other in pattern space, so the count itself is a property of a
// drape, not checked here).
TEST(SelfIntersections, AcceptsTheWeldedGarments) {
  for (const char* g : {"tshirt", "dress"}) {
    const sim::Garment garment = sim::make_garment(pattern_dir() / (std::string(g) + ".json"), "M", 0.05);
    EXPECT_NO_THROW(sim::count_self_intersections(garment.welded(garment.rest))) << g;
  }
}
