#include "vfit/sim/collider.hpp"
#include "vfit/sim/scene.hpp"
#include "vfit/sim/self_intersections.hpp"
#include "vfit/sim/untangle.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

using namespace vfit;

namespace {
/// A 20 cm sheet (2 cm edges) in the x–z plane, its half x > 0 folded over onto the other half
/// `gap` above it: two layers, joined along the fold line x = 0.
TriMesh folded_sheet(double gap) {
  TriMesh m;
  sim::make_rectangle(0.2, 0.2, 0.02, m.V, m.F);
  m.V.rowwise() -= m.V.colwise().mean();
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    if (m.V(i, 0) > 1e-9) m.V.row(i) << -m.V(i, 0), gap, m.V(i, 2);
  return m;
}

/// The vertex of the layer at height `y` farthest from the fold (x most negative), nearest z = 0.
Eigen::Index far_vertex(const TriMesh& m, double y) {
  Eigen::Index best = -1;
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    if (std::abs(m.V(i, 1) - y) > 1e-9 || m.V(i, 0) > -0.05) continue;
    if (best < 0 || std::abs(m.V(i, 2)) + std::abs(m.V(i, 0) + 0.06) < std::abs(m.V(best, 2)) + std::abs(m.V(best, 0) + 0.06)) best = i;
  }
  return best;
}
}  // namespace

// A vertex of the upper layer pushed 5 mm down through the lower one: its edges all pierce the
// lower layer, so the flood fill closes it off as a region of one, and the untangler puts it back
// 2 mm (the thickness) above the lower layer — the side its neighbours are on — moving nothing
// else. The count after is the independent CGAL one. The same scene turned and shifted gives the
// same moves, turned and shifted.
TEST(Untangle, PutsAVertexPushedThroughTheOtherLayerBackOnItsSide) {
  TriMesh m = folded_sheet(0.002);
  ASSERT_EQ(sim::count_self_intersections(m), 0);
  const Eigen::Index v = far_vertex(m, 0.002);
  ASSERT_GE(v, 0);
  m.V(v, 1) = -0.005;
  ASSERT_GT(sim::count_self_intersections(m), 0);
  const TriMesh before = m;
  const sim::UntangleResult r = sim::untangle(m.V, m.F);
  EXPECT_GT(r.pairs_before, 0);
  EXPECT_EQ(r.pairs_after, 0);
  EXPECT_EQ(sim::count_self_intersections(m), 0);
  EXPECT_EQ(r.moved_vertices, 1);
  EXPECT_NEAR(m.V(v, 1), 0.002, 1e-9);  // 2 mm above the lower layer (y = 0)
  EXPECT_NEAR(r.max_move, 0.007, 1e-9);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    if (i != v) {
      EXPECT_EQ(m.V.row(i), before.V.row(i)) << i;
    }

  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::RowVector3d t(0.3, 1.1, -0.4);
  TriMesh turned = before;
  turned.V = (before.V * R.transpose()).rowwise() + t;
  const sim::UntangleResult rt = sim::untangle(turned.V, turned.F);
  EXPECT_EQ(rt.pairs_after, 0);
  EXPECT_EQ(rt.moved_vertices, r.moved_vertices);
  const RowMatrixX3d back = (turned.V.rowwise() - t) * R;
  EXPECT_LT((back - m.V).cwiseAbs().maxCoeff(), 1e-9);
}

// Two sheets slotted into each other (one horizontal, one upright, overlapping 1 cm past each
// other's edge): the contour runs from one sheet's edge to the other's, closes off no region,
// and only shrinking it (the contour-length gradient) parts them.
TEST(Untangle, PartsTwoSheetsSlottedIntoEachOther) {
  TriMesh a;
  sim::make_rectangle(0.2, 0.2, 0.02, a.V, a.F);
  a.V.rowwise() -= a.V.colwise().mean();  // y = 0, x and z in ±0.1
  TriMesh two;
  two.V.resize(2 * a.V.rows(), 3);
  two.F.resize(2 * a.F.rows(), 3);
  two.V.topRows(a.V.rows()) = a.V;
  // The second sheet upright at x = 0.0013 (between grid lines), z from 0.09 to 0.29, y ±0.1.
  for (Eigen::Index i = 0; i < a.V.rows(); ++i) two.V.row(a.V.rows() + i) << 0.0013, a.V(i, 0) + 0.0011, a.V(i, 2) + 0.19;
  two.F.topRows(a.F.rows()) = a.F;
  two.F.bottomRows(a.F.rows()) = a.F.array() + static_cast<int>(a.V.rows());
  ASSERT_GT(sim::count_self_intersections(two), 0);
  const sim::UntangleResult r = sim::untangle(two.V, two.F);  // the shipped options
  EXPECT_GT(r.pairs_before, 0);
  EXPECT_EQ(r.pairs_after, 0);
  EXPECT_EQ(sim::count_self_intersections(two), 0);
  EXPECT_GT(r.rounds, 1);                // contour rounds, not one region move
  EXPECT_LT(r.max_move, 0.03);           // parted locally
  EXPECT_LT(r.moved_vertices, 20);
}

// With a body (a cylinder whose top lies 0.5 mm under the lower layer), a vertex of the lower
// layer pushed up through the upper one is not put back down within 1 mm of the body: the moves
// that would are refused, and the untangler parts the layers by moving the upper layer instead.
// Without the body the vertex itself goes back down to 0.5 mm above the cylinder's top.
TEST(Untangle, KeepsItsMovesOutOfTheBody) {
  TriMesh m = folded_sheet(0.002);
  const Eigen::Index v = far_vertex(m, 0.0);
  ASSERT_GE(v, 0);
  m.V(v, 1) = 0.006;
  const TriMesh start = m;
  ASSERT_GT(sim::count_self_intersections(m), 0);
  const sim::MeshCollider body(sim::make_cylinder(Eigen::Vector3d(0, -0.0005, 0), 0.3, 0.2));
  auto height = [&](const TriMesh& t, Eigen::Index i) {
    sim::Contact c;
    return body.query(t.V.row(i).transpose(), 1.0, c) ? c.distance : 1.0;
  };
  TriMesh free = start;
  const sim::UntangleResult rf = sim::untangle(free.V, free.F);
  EXPECT_EQ(rf.pairs_after, 0);
  EXPECT_NEAR(height(free, v), 0.0005, 1e-6);  // back under the upper layer, 0.5 mm over the body
  const sim::UntangleResult rb = sim::untangle(m.V, m.F, {}, &body);
  EXPECT_EQ(rb.pairs_after, 0);
  EXPECT_EQ(sim::count_self_intersections(m), 0);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    EXPECT_GE(height(m, i), std::min(0.001, height(start, i)) - 1e-12) << i;
  EXPECT_GT(height(m, v), 0.001);
}
