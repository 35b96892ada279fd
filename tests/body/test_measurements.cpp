#include "vfit/body/measurements.hpp"
#include "vfit/body/section.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace vfit;
using namespace vfit::body;

namespace {
// A closed elliptic prism (semi-axes a along x, b along z), y in [0, h], n segments around.
TriMesh prism(double a, double b, double h, int n, double notch = 0.0) {
  TriMesh m;
  m.V.resize(2 * n + 2, 3);
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    // An inward notch at the back (like the cleft between the buttocks) when notch > 0.
    const double r = (std::abs(t - 1.5 * M_PI) < 0.15) ? 1.0 - notch : 1.0;
    m.V.row(i) << r * a * std::cos(t), 0, r * b * std::sin(t);
    m.V.row(n + i) << r * a * std::cos(t), h, r * b * std::sin(t);
  }
  m.V.row(2 * n) << 0, 0, 0;
  m.V.row(2 * n + 1) << 0, h, 0;
  m.F.resize(4 * n, 3);
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    m.F.row(4 * i) << i, j, n + j;
    m.F.row(4 * i + 1) << i, n + j, n + i;
    m.F.row(4 * i + 2) << 2 * n, j, i;
    m.F.row(4 * i + 3) << 2 * n + 1, n + i, n + j;
  }
  return m;
}
}  // namespace

TEST(Section, CircleGirthIsTwoPiR) {
  const TriMesh m = prism(0.15, 0.15, 1.0, 720);
  const Slicer s(m);
  const auto loops = s.slice(0.4);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_TRUE(loops[0].closed);
  EXPECT_NEAR(loops[0].perimeter(), 2 * M_PI * 0.15, 1e-4);
  EXPECT_NEAR(loops[0].hull_perimeter(), 2 * M_PI * 0.15, 1e-4);
}

TEST(Section, EllipseGirthMatchesRamanujan) {
  const double a = 0.16, b = 0.11;
  const double h = std::pow(a - b, 2) / std::pow(a + b, 2);
  const double ramanujan = M_PI * (a + b) * (1 + 3 * h / (10 + std::sqrt(4 - 3 * h)));
  const Slicer s(prism(a, b, 1.0, 1440));
  EXPECT_NEAR(s.central_loop(0.7).perimeter(), ramanujan, 2e-4);
}

TEST(Section, HullBridgesAHollowThatTheClosedGirthFollows) {
  const Slicer s(prism(0.15, 0.12, 1.0, 720, 0.3));
  const auto loop = s.central_loop(0.5);
  EXPECT_GT(loop.perimeter(), loop.hull_perimeter() + 0.01);
}

TEST(Section, SeparateBodiesGiveSeparateLoopsAndCentralPicksTheMiddle) {
  TriMesh a = prism(0.1, 0.1, 1, 64), b = prism(0.03, 0.03, 1, 32);
  TriMesh m;
  m.V.resize(a.V.rows() + b.V.rows(), 3);
  m.V << a.V, (b.V.rowwise() + Eigen::RowVector3d(0.3, 0, 0));
  m.F.resize(a.F.rows() + b.F.rows(), 3);
  m.F << a.F, (b.F.array() + static_cast<int>(a.V.rows())).matrix();
  const Slicer s(m);
  EXPECT_EQ(s.slice(0.5).size(), 2u);
  EXPECT_LT(s.central_loop(0.5).max_x(), 0.11);
}

TEST(Measurements, DefaultBodyMatchesTheReferenceTapeMeasures) {
  // data/makehuman/README.md (independent implementation): default female, 1/3 ethnic mix:
  // bust 84 cm, waist 65 cm (convex-hull sections of the torso).
  BodyParams p;
  p.african = p.asian = p.caucasian = 1.0 / 3.0;
  const Measurements m = measure(BodyModel::shipped().build(p));
  EXPECT_NEAR(m.height, 1.590, 0.003);
  EXPECT_NEAR(m.bust, 0.84, 0.01);
  EXPECT_NEAR(m.waist, 0.65, 0.01);
  // Ordering sanity: levels from the floor up, girths in anatomical order.
  EXPECT_LT(m.hips_level, m.waist_level);
  EXPECT_LT(m.waist_level, m.underbust_level);
  EXPECT_LT(m.underbust_level, m.bust_level);
  EXPECT_LT(m.underbust, m.bust);
  EXPECT_LT(m.waist, m.hips);
  EXPECT_GT(m.inseam, 0.4 * m.height);
  EXPECT_LT(m.inseam, 0.5 * m.height);
}

TEST(Measurements, SlidersMoveTheirMeasurement) {
  BodyParams p;
  const Measurements base = measure(BodyModel::shipped().build(p));
  p.measure_slider("bust-circ") = 1;
  p.measure_slider("waist-circ") = -1;
  p.measure_slider("hips-circ") = 1;
  const Measurements m = measure(BodyModel::shipped().build(p));
  EXPECT_GT(m.bust, base.bust + 0.05);
  EXPECT_LT(m.waist, base.waist - 0.02);
  EXPECT_GT(m.hips, base.hips + 0.05);
  EXPECT_NEAR(m.height, base.height, 0.002);
}
