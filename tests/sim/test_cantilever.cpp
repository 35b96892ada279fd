// Peirce's cantilever (sim/cantilever.hpp): the heavy elastica as the reference, checked against
// linear beam theory and the BS 3356 bending-length rule, and the simulated strip against it, in
// several frames.
#include "vfit/sim/cantilever.hpp"

#include "vfit/core/error.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace vfit;
using namespace vfit::sim;

namespace {
constexpr double kDeg = M_PI / 180;

/// A strip fabric with the bending rigidity and density given and a woven's membrane.
Fabric strip_fabric(double bending, double density) {
  Fabric f;
  f.name = "strip";
  f.density = density;
  f.stretch_warp = 2000;
  f.stretch_weft = 1500;
  f.shear = 150;
  f.bending = bending;
  f.stiffening = 0;
  return f;
}
}  // namespace

TEST(Cantilever, ElasticaMatchesBeamTheoryAndTheBendingLengthRule) {
  // A short overhang bends as a linear beam: tip deflection w·l⁴/(8B) = λ⁴/8 in units of c,
  // tip slope w·l³/(6B) = λ³/6.
  const ElasticaTip small = heavy_elastica(0.3);
  EXPECT_NEAR(-small.y, std::pow(0.3, 4) / 8, 2e-3 * std::pow(0.3, 4) / 8);
  EXPECT_NEAR(small.angle, std::pow(0.3, 3) / 6, 2e-3 * std::pow(0.3, 3) / 6);
  EXPECT_NEAR(small.x, 0.3, 1e-4);
  // BS 3356 / Peirce: an overhang of twice the bending length bends the chord 41.5°.
  EXPECT_NEAR(heavy_elastica(2.0).chord_angle() / kDeg, 41.5, 0.5);
  // Inextensible: the tip stays within the overhang's reach, and bends more with λ.
  for (double lambda : {0.5, 1.0, 2.0, 4.0, elastica_max_overhang}) {
    const ElasticaTip t = heavy_elastica(lambda);
    EXPECT_LE(std::hypot(t.x, t.y), lambda * (1 + 1e-9));
    EXPECT_GT(t.chord_angle(), heavy_elastica(0.9 * lambda).chord_angle());
    EXPECT_LT(t.y, 0);  // the tip hangs below the clamp
    EXPECT_GT(t.x, 0);
    EXPECT_LT(t.angle, M_PI / 2);
  }
  EXPECT_THROW(heavy_elastica(0), Error);
  EXPECT_THROW(heavy_elastica(5.0), Error);  // past the shooting's reach: a curled branch, not an answer
  // The inverse: the overhang whose chord falls a given angle, and the rigidity it implies.
  for (double lambda : {0.5, 2.0, 4.0}) EXPECT_NEAR(elastica_overhang(heavy_elastica(lambda).chord_angle()), lambda, 1e-6);
  EXPECT_NEAR(elastica_overhang(41.5 * kDeg), 2.0, 0.02);
  EXPECT_NEAR(bending_ratio_from_chord(heavy_elastica(2.0).chord_angle()), 1.0, 1e-6);
  EXPECT_LT(bending_ratio_from_chord(45 * kDeg), 1.0);  // a strip that sags more is softer
  EXPECT_THROW(elastica_overhang(0), Error);
  EXPECT_THROW(elastica_overhang(85 * kDeg), Error);
}

TEST(Cantilever, SimulatedStripBendsAsTheHeavyElastica) {
  // The shipped fabrics' rigidities and densities (cotton_jersey, woven_cotton_poly), at the BS
  // 3356 overhang l = 2c and at l = c, 3 mm edges. The discrete strip sags a little more than
  // the elastica (measured: the chord 0.7-1.3° steeper at 2c, 0.4-0.8° at c, the tip within
  // 2 % of l; 3-5° and 1.6° before B's calibration was measured on a relaxed cylinder and the
  // border's triangles were given their share of bending, energies.hpp and cloth_model.hpp). A
  // wrong unit or calibration of B, of the density or of gravity moves the chord by 10° or more
  // (B twice or half as stiff: 31° / 52° at 2c instead of 41.5°; the uncalibrated energy fails
  // this test).
  for (const auto& [bending, density] : {std::pair{1.5e-5, 0.187}, std::pair{6e-5, 0.15}}) {
    const Fabric fab = strip_fabric(bending, density);
    const double c = bending_length(fab);
    EXPECT_NEAR(c, std::cbrt(bending / (density * 9.81)), 1e-15);
    for (double lambda : {1.0, 2.0}) {
      CantileverOptions o;
      o.overhang = lambda * c;
      o.edge = 0.003;
      const CantileverResult s = cantilever(fab, o);
      const ElasticaTip e = heavy_elastica(lambda);
      EXPECT_TRUE(s.converged) << "B " << bending << ", λ " << lambda;
      EXPECT_NEAR(s.tip_along, c * e.x, 0.03 * o.overhang) << "B " << bending << ", λ " << lambda;
      EXPECT_NEAR(s.tip_up, c * e.y, 0.03 * o.overhang) << "B " << bending << ", λ " << lambda;
      const double steeper = (s.chord_angle - e.chord_angle()) / kDeg;
      EXPECT_GT(steeper, -0.5) << "B " << bending << ", λ " << lambda;
      EXPECT_LT(steeper, lambda == 2.0 ? 2.5 : 1.5) << "B " << bending << ", λ " << lambda;
    }
  }
}

TEST(Cantilever, SameBendWhateverFrameTheStripLiesIn) {
  // The strip along x with y up (in x–z), turned 30° about the vertical, and lying in x–y with z
  // up (gravity along −z): the same mesh and the same tip, relative to the clamp edge, to
  // rounding. With the warp across the strip instead of along it the membrane differs (1500
  // against 2000 N/m along) but the bending does not: the tip moves by microns.
  const Fabric fab = strip_fabric(6e-5, 0.15);
  CantileverOptions o;
  o.overhang = 2 * bending_length(fab);
  o.edge = 0.004;
  const CantileverResult ref = cantilever(fab, o);
  ASSERT_TRUE(ref.converged);
  ASSERT_LT(ref.tip_up, -0.3 * o.overhang);  // it does bend
  const double a = 30 * kDeg;
  for (const auto& [along, up] : {std::pair{Eigen::Vector3d(std::cos(a), 0, std::sin(a)), Eigen::Vector3d(0, 1, 0)},
                                  std::pair{Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, 1)},
                                  std::pair{Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(1, 0, 0)}}) {
    CantileverOptions r = o;
    r.along = along;
    r.up = up;
    const CantileverResult s = cantilever(fab, r);
    EXPECT_EQ(s.vertices, ref.vertices);
    EXPECT_NEAR(s.tip_along, ref.tip_along, 1e-7) << along.transpose() << " / " << up.transpose();
    EXPECT_NEAR(s.tip_up, ref.tip_up, 1e-7) << along.transpose() << " / " << up.transpose();
  }
  CantileverOptions w = o;
  w.warp_along = false;
  const CantileverResult s = cantilever(fab, w);
  EXPECT_NEAR(s.tip_up, ref.tip_up, 1e-3 * o.overhang);
  EXPECT_NEAR(s.tip_along, ref.tip_along, 1e-3 * o.overhang);
}

TEST(Cantilever, BendingLengthRuleRecoversTheFabricsBendingLength) {
  // BS 3356 run on the simulated strip: the overhang whose chord falls 41.5°, halved, against
  // c = (B/(ρg))^(1/3) — within 3 % at 4 mm edges (measured 1.6 % short: B 5 % low; 5 % short,
  // B 15 % low, before the relaxed calibration and the border's share of bending).
  const Fabric fab = strip_fabric(6e-5, 0.15);
  CantileverOptions o;
  o.edge = 0.004;
  const double c = bending_length(fab), measured = peirce_overhang(fab, o, 5e-3) / 2;
  EXPECT_NEAR(measured / c, 1.0, 0.03) << "measured " << measured << " m, nominal " << c << " m";
  // The same from the chord at 2c on one meshing: within 8 % of B (measured 0.95 ± 0.01 over
  // nine meshings at 4 mm edges).
  o.overhang = 2 * c;
  EXPECT_NEAR(bending_ratio_from_chord(cantilever(fab, o).chord_angle), 1.0, 0.08);
  EXPECT_LT(measured, c * 1.01);  // the discrete strip is, if anything, softer
}
