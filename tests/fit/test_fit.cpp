// The fit measures on cases with known answers: a flat sheet stretched by a known amount, a
// cylinder garment around a cylinder body, and lengths against placed landmarks; the labels,
// the recommendation, the body regions, the rest shape of the shipped garments and its rule I/O.
#include "vfit/body/body_regions.hpp"
#include "vfit/core/error.hpp"
#include "vfit/core/paths.hpp"
#include "vfit/fit/body_curvature.hpp"
#include "vfit/fit/fit_labels.hpp"
#include "vfit/fit/garment_fit.hpp"
#include "vfit/fit/strain.hpp"
#include "vfit/learn/rule.hpp"
#include "vfit/pipeline/fit_sizes.hpp"
#include "vfit/sim/garment.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

using namespace vfit;

namespace {

/// A grid sheet, n×n squares of `h` m, in the grain frame (x = warp, y = weft), two triangles per square.
struct Sheet {
  RowMatrixX3d X;
  RowMatrixX3i F;
  GarmentRest rest;
};

/// No features, the cotton jersey's membrane stiffness (N/m) and stretch limit.
void jersey(Sheet& s) {
  s.rest.feature = Eigen::VectorXi::Zero(s.X.rows());
  s.rest.stretch_warp = 140;
  s.rest.stretch_weft = 90;
  s.rest.shear = 30;
  s.rest.stretch_limit = 0.05;
}

Sheet make_sheet(int n, double h, const Eigen::Matrix2d& deform) {
  Sheet s;
  s.X.resize((n + 1) * (n + 1), 3);
  RowMatrixX3d R(s.X.rows(), 3);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const Eigen::Vector2d p(i * h, j * h), q = deform * p;
      R.row(j * (n + 1) + i) << p.x(), p.y(), 0;
      s.X.row(j * (n + 1) + i) << q.x(), q.y(), 0;
    }
  s.F.resize(2 * n * n, 3);
  int f = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      s.F.row(f++) << a, b, d;
      s.F.row(f++) << a, d, c;
    }
  s.rest.rest.resize(s.F.rows(), 4);
  for (int k = 0; k < s.F.rows(); ++k) {
    const Eigen::RowVector3d e1 = R.row(s.F(k, 1)) - R.row(s.F(k, 0)), e2 = R.row(s.F(k, 2)) - R.row(s.F(k, 0));
    s.rest.rest.row(k) << e1.x(), e1.y(), e2.x(), e2.y();
  }
  jersey(s);
  return s;
}

/// A capped-free cylinder around the y axis: radius r, from y0 to y1, `na` around, `nh` up;
/// outward-facing triangles.
TriMesh cylinder(double r, double y0, double y1, int na, int nh, double angle0 = 0) {
  TriMesh m;
  m.V.resize(na * (nh + 1), 3);
  for (int j = 0; j <= nh; ++j)
    for (int i = 0; i < na; ++i) {
      const double t = angle0 + 2 * M_PI * i / na;
      m.V.row(j * na + i) << r * std::sin(t), y0 + (y1 - y0) * j / nh, r * std::cos(t);
    }
  m.F.resize(2 * na * nh, 3);
  int f = 0;
  for (int j = 0; j < nh; ++j)
    for (int i = 0; i < na; ++i) {
      const int a = j * na + i, b = j * na + (i + 1) % na, c = a + na, d = b + na;
      m.F.row(f++) << a, b, d;
      m.F.row(f++) << a, d, c;
    }
  return m;
}

fit::FitBody cylinder_body(double R) {
  fit::FitBody b;
  b.skin = cylinder(R, 0.0, 1.0, 96, 40);
  b.region.assign(b.skin.num_vertices(), static_cast<int>(body::Region::Bust));
  b.hips_level = 0.3;
  b.knee_level = 0.1;
  b.shoulder = {Eigen::Vector3d(0.2, 0.9, 0), Eigen::Vector3d(-0.2, 0.9, 0)};
  b.elbow = {Eigen::Vector3d(0.2, 0.6, 0), Eigen::Vector3d(-0.2, 0.6, 0)};
  return b;
}

/// A cylinder garment of radius rg around the body's axis, 0.4–0.6 m high, whose flat pattern
/// is shorter around by the factor 1 + hoop (weft, around) and 1 + axial (warp, along y).
Sheet cylinder_garment(double rg, double hoop, double axial, int na = 96, int nh = 10) {
  Sheet s;
  const TriMesh m = cylinder(rg, 0.4, 0.6, na, nh, M_PI / na);
  s.X = m.V;
  s.F = m.F;
  const double chord = 2 * rg * std::sin(M_PI / na), dy = 0.2 / nh;
  s.rest.rest.resize(s.F.rows(), 4);
  // Material coordinates: u = height (warp), v = arc position around (weft), each shrunk.
  auto uv = [&](int v, int ref) {
    const int i = v % na, j = v / na, iref = ref % na;
    int di = i - iref;
    if (di > na / 2) di -= na;
    if (di < -na / 2) di += na;
    return Eigen::Vector2d(j * dy / (1 + axial), di * chord / (1 + hoop));
  };
  for (int f = 0; f < s.F.rows(); ++f) {
    const int a = s.F(f, 0);
    const Eigen::Vector2d p0 = uv(a, a), p1 = uv(s.F(f, 1), a), p2 = uv(s.F(f, 2), a);
    // Outward faces seen from outside: (u up, v around) must be counter-clockwise, so v runs
    // against the angle; flip v to keep the orientation positive.
    const Eigen::Vector2d e1 = p1 - p0, e2 = p2 - p0;
    s.rest.rest.row(f) << e1.x(), -e1.y(), e2.x(), -e2.y();
  }
  jersey(s);
  return s;
}

}  // namespace

TEST(Strain, StretchedSheetHasItsWarpWeftAndShearStrains) {
  Eigen::Matrix2d D;
  D << 1.10, 0, 0, 0.95;  // warp +10 %, weft −5 %
  const Sheet s = make_sheet(6, 0.02, D);
  const fit::FaceStrain st = fit::face_strain(s.X, s.F, s.rest);
  for (int f = 0; f < s.F.rows(); ++f) {
    EXPECT_NEAR(st.warp[f], 0.10, 1e-12);
    EXPECT_NEAR(st.weft[f], -0.05, 1e-12);
    EXPECT_NEAR(st.shear[f], 0.0, 1e-12);
    // Tension: the warp's stiffness × strain along the warp; the compressed weft carries none.
    const Eigen::Vector3d u = Eigen::Vector3d::UnitX(), v = Eigen::Vector3d::UnitY();
    EXPECT_NEAR(u.dot(st.tension[f] * u), 140 * 0.10, 1e-9);
    EXPECT_NEAR(v.dot(st.tension[f] * v), 0.0, 1e-9);
  }
  // Simple shear x += 0.1·y: γ = π/2 − angle between (1,0) and (0.1,1).
  Eigen::Matrix2d S;
  S << 1, 0.1, 0, 1;
  const Sheet sh = make_sheet(3, 0.02, S);
  const fit::FaceStrain ss = fit::face_strain(sh.X, sh.F, sh.rest);
  EXPECT_NEAR(ss.shear[0], std::atan(0.1), 1e-12);
  EXPECT_NEAR(ss.weft[0], std::sqrt(1.01) - 1, 1e-12);
  EXPECT_NEAR(ss.warp[0], 0.0, 1e-12);
}

TEST(Strain, IsInvariantToMovingTheDrapedSheetRigidly) {
  Eigen::Matrix2d D;
  D << 1.04, 0.02, 0, 1.01;
  const Sheet s = make_sheet(5, 0.03, D);
  const fit::FaceStrain a = fit::face_strain(s.X, s.F, s.rest);
  const Eigen::Matrix3d Rot = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const RowMatrixX3d Y = ((s.X * Rot.transpose()).rowwise() + Eigen::RowVector3d(0.3, -1, 2)).eval();
  const fit::FaceStrain b = fit::face_strain(Y, s.F, s.rest);
  EXPECT_LT((a.warp - b.warp).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((a.weft - b.weft).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((a.shear - b.shear).cwiseAbs().maxCoeff(), 1e-12);
  // A 3 % warp stretch is not a 3 % weft stretch: swapping the grain changes the answer.
  Sheet t = s;
  for (int f = 0; f < t.rest.rest.rows(); ++f) t.rest.rest.row(f) << s.rest.rest(f, 1), -s.rest.rest(f, 0), s.rest.rest(f, 3), -s.rest.rest(f, 2);
  const fit::FaceStrain c = fit::face_strain(s.X, s.F, t.rest);
  EXPECT_GT((a.warp - c.warp).cwiseAbs().maxCoeff(), 0.01);
}

TEST(BodyCurvature, CylinderHasCurvatureOneOverRAcrossAndZeroAlong) {
  const double R = 0.15;
  const TriMesh c = cylinder(R, 0, 1, 96, 40);
  const RowMatrixX3d N = vertex_normals(c.V, c.F);
  const auto adj = vertex_adjacency(c.F, c.num_vertices());
  const int v = 20 * 96 + 7;
  const Eigen::Matrix3d C = fit::curvature_tensor(c.V, N, adj, v);
  const Eigen::Vector3d p = c.V.row(v).transpose();
  const Eigen::Vector3d n = Eigen::Vector3d(p.x(), 0, p.z()).normalized(), axis = Eigen::Vector3d::UnitY(), around = axis.cross(n);
  EXPECT_NEAR(around.dot(C * around), 1 / R, 0.02 / R);
  EXPECT_NEAR(axis.dot(C * axis), 0.0, 0.02 / R);
  EXPECT_NEAR(n.dot(C * n), 0.0, 1e-6);
}

TEST(GarmentFit, CylinderGarmentHasItsGapAsEaseAndLaplacePressure) {
  const double R = 0.15;
  fit::FitMeasurer m(cylinder_body(R));
  // 10 mm of ease, unstretched: ease 10 mm (the garment's vertices sit between the body's,
  // whose flat facets lie up to R(1 − cos(π/96)) = 0.08 mm inside the circle), no pressure.
  {
    const Sheet g = cylinder_garment(R + 0.010, 0, 0);
    const fit::GarmentFit f = m.measure(g.X, g.F, g.rest);
    ASSERT_TRUE(f.regions[0].has_value());
    EXPECT_NEAR(f.regions[0]->ease_mean_mm, 10.0, 0.1);
    EXPECT_NEAR(f.regions[0]->ease_min_mm, 10.0, 0.1);
    EXPECT_NEAR(f.regions[0]->stretch_p95_pct, 0.0, 1e-6);
    EXPECT_EQ(f.regions[0]->contact_fraction, 0.0);
    for (int r = 1; r < fit::kFitRegions; ++r) EXPECT_FALSE(f.regions[r].has_value()) << r;
  }
  // Hints kept from another garment of the same topology (1 mm off the body) give the same measures.
  {
    fit::MeasureHints hints;
    const Sheet near = cylinder_garment(R + 0.001, 0, 0), g = cylinder_garment(R + 0.010, 0, 0);
    m.measure(near.X, near.F, near.rest, &hints);
    EXPECT_EQ(static_cast<Eigen::Index>(hints.torso.size()), near.X.rows());
    const fit::GarmentFit a = m.measure(g.X, g.F, g.rest, &hints), b = m.measure(g.X, g.F, g.rest);
    EXPECT_EQ(a.ease_mm, b.ease_mm);
    EXPECT_EQ(a.pressure_kpa, b.pressure_kpa);
  }
  // In contact (1 mm gap) and stretched 4 % around: hoop tension T = k_weft·0.04, pressure
  // T/R (Laplace) — 90 N/m × 0.04 / 0.15 m = 24 Pa.
  {
    const Sheet g = cylinder_garment(R + 0.001, 0.04, 0);
    const fit::GarmentFit f = m.measure(g.X, g.F, g.rest);
    ASSERT_TRUE(f.regions[0].has_value());
    const auto& r = *f.regions[0];
    EXPECT_NEAR(r.weft_p95_pct, 4.0, 1e-6);
    EXPECT_NEAR(r.warp_p95_pct, 0.0, 1e-6);
    EXPECT_NEAR(r.stretch_p95_pct, 4.0, 1e-6);
    EXPECT_NEAR(r.weft_mean_pct, 4.0, 1e-6);  // the girth stretch
    EXPECT_EQ(r.contact_fraction, 1.0);
    const double expected_kpa = 90 * 0.04 / R / 1000;
    EXPECT_NEAR(r.pressure_p95_kpa, expected_kpa, 0.03 * expected_kpa);
    EXPECT_NEAR(r.pressure_mean_kpa, expected_kpa, 0.03 * expected_kpa);
    EXPECT_NEAR(f.pressure_kpa.mean(), expected_kpa, 0.03 * expected_kpa);
  }
  // Compressed around by 3 % (a pattern wider than the cylinder): no girth stretch, no tension, no pressure.
  {
    const Sheet g = cylinder_garment(R + 0.001, -0.03, 0);
    const fit::GarmentFit f = m.measure(g.X, g.F, g.rest);
    EXPECT_NEAR(f.regions[0]->weft_p95_pct, -3.0, 1e-6);
    EXPECT_NEAR(f.regions[0]->weft_mean_pct, 0.0, 1e-12);
    EXPECT_NEAR(f.regions[0]->pressure_max_kpa, 0.0, 1e-12);
  }
  // Stretched along the axis instead: the tension runs along a straight line of the body, no pressure.
  {
    const Sheet g = cylinder_garment(R + 0.001, 0, 0.04);
    const fit::GarmentFit f = m.measure(g.X, g.F, g.rest);
    EXPECT_NEAR(f.regions[0]->warp_p95_pct, 4.0, 1e-6);
    EXPECT_LT(f.regions[0]->pressure_p95_kpa, 0.05 * 90 * 0.04 / R / 1000);
  }
}

TEST(GarmentFit, TheUpperArmsAreMeasuredOnSleevesOnly) {
  // A body whose skin is all labelled "upper arms": a body panel next to it (a sleeveless
  // armhole rim) is counted at the shoulders, a sleeve at the upper arms.
  fit::FitBody b = cylinder_body(0.15);
  b.region.assign(b.skin.num_vertices(), static_cast<int>(body::Region::UpperArms));
  fit::FitMeasurer m(b);
  Sheet g = cylinder_garment(0.16, 0, 0);
  fit::GarmentFit f = m.measure(g.X, g.F, g.rest);
  EXPECT_FALSE(f.regions[static_cast<int>(fit::FitRegion::UpperArms)].has_value());
  ASSERT_TRUE(f.regions[static_cast<int>(fit::FitRegion::Shoulders)].has_value());
  EXPECT_NEAR(f.regions[static_cast<int>(fit::FitRegion::Shoulders)]->ease_mean_mm, 10.0, 0.1);
  g.rest.feature.setConstant(static_cast<int>(GarmentFeature::SleevePanel));
  f = m.measure(g.X, g.F, g.rest);
  EXPECT_TRUE(f.regions[static_cast<int>(fit::FitRegion::UpperArms)].has_value());
  EXPECT_FALSE(f.regions[static_cast<int>(fit::FitRegion::Shoulders)].has_value());
}

TEST(GarmentFit, LengthsAreMeasuredFromTheHemAndSleeveEnds) {
  fit::FitMeasurer m(cylinder_body(0.15));
  Sheet g = cylinder_garment(0.16, 0, 0, 96, 10);
  // The bottom ring (y = 0.4) is the hem; two vertices placed on the left "arm" are a sleeve end
  // halfway between its shoulder (y 0.9) and elbow (y 0.6): 15 cm above the elbow.
  for (int i = 0; i < 96; ++i) g.rest.feature[i] = static_cast<int>(GarmentFeature::Hem);
  g.rest.feature[11 * 96 - 1] = static_cast<int>(GarmentFeature::SleeveEndLeft);
  g.rest.feature[11 * 96 - 2] = static_cast<int>(GarmentFeature::SleeveEndLeft);
  g.X.row(11 * 96 - 1) << 0.21, 0.75, 0;
  g.X.row(11 * 96 - 2) << 0.19, 0.75, 0;
  const fit::GarmentFit f = m.measure(g.X, g.F, g.rest);
  EXPECT_NEAR(f.length.hem_height_m, 0.4, 1e-12);
  EXPECT_NEAR(f.length.hem_below_hips_cm, -10.0, 1e-9);  // the hem is 10 cm above the hips (0.3 m)
  EXPECT_NEAR(f.length.hem_below_knee_cm, -30.0, 1e-9);
  ASSERT_TRUE(f.length.sleeve_above_elbow_cm[0].has_value());
  EXPECT_NEAR(*f.length.sleeve_above_elbow_cm[0], 15.0, 1e-9);
  EXPECT_FALSE(f.length.sleeve_above_elbow_cm[1].has_value());
  ASSERT_TRUE(f.regions[static_cast<int>(fit::FitRegion::Hem)].has_value());
  EXPECT_NEAR(f.regions[static_cast<int>(fit::FitRegion::Hem)]->ease_mean_mm, 10.0, 0.1);
}

TEST(GarmentFit, RefusesAGarmentWithoutRestShapeOrOfAnotherSize) {
  fit::FitMeasurer m(cylinder_body(0.15));
  Sheet g = cylinder_garment(0.16, 0, 0);
  EXPECT_THROW(m.measure(g.X, g.F, GarmentRest{}), InputError);
  EXPECT_THROW(m.measure(g.X.topRows(100), g.F, g.rest), InputError);
  g.X(3, 1) = std::nan("");
  EXPECT_THROW(m.measure(g.X, g.F, g.rest), InputError);
}

TEST(FitLabels, ThresholdsDecideTheLabelAndTheSmallestUntightSizeIsRecommended) {
  const fit::FitThresholds t = fit::load_thresholds();
  fit::RegionFit r;
  r.ease_mean_mm = 15;
  EXPECT_EQ(fit::label_region(fit::FitRegion::Bust, r, 5, t).label, fit::Label::Good);
  r.ease_mean_mm = t.ease[0].loose_above + 1;
  EXPECT_EQ(fit::label_region(fit::FitRegion::Bust, r, 5, t).label, fit::Label::Loose);
  r.ease_mean_mm = t.ease[0].too_loose_above + 1;
  EXPECT_EQ(fit::label_region(fit::FitRegion::Bust, r, 5, t).label, fit::Label::TooLoose);
  r.ease_mean_mm = t.ease[0].snug_below - 1;
  EXPECT_EQ(fit::label_region(fit::FitRegion::Bust, r, 5, t).label, fit::Label::Snug);
  r.ease_mean_mm = 15;
  r.weft_mean_pct = 5.5;
  // A region hanging free (no vertex touching) is not made tight by the body, whatever its stretch.
  r.contact_fraction = 0;
  EXPECT_EQ(fit::label_region(fit::FitRegion::Bust, r, 5, t).label, fit::Label::Good);
  r.contact_fraction = 0.05;
  const auto tight = fit::label_region(fit::FitRegion::Bust, r, 5, t);
  EXPECT_EQ(tight.label, fit::Label::TooTight);
  EXPECT_NE(tight.why.find("stretch"), std::string::npos);
  r.weft_mean_pct = 0;
  r.stretch_p95_pct = 9;  // a few stretched faces do not make a region tight: the labels read the mean girth stretch
  EXPECT_EQ(fit::label_region(fit::FitRegion::Bust, r, 5, t).label, fit::Label::Good);
  // A contact pressure counts over a band of contact, not at a point.
  r.pressure_mean_kpa = t.pressure_too_tight_kpa + 0.1;
  r.contact_fraction = t.pressure_min_contact_share / 2;
  EXPECT_EQ(fit::label_region(fit::FitRegion::Bust, r, 5, t).label, fit::Label::Good);
  r.contact_fraction = t.pressure_min_contact_share;
  EXPECT_EQ(fit::label_region(fit::FitRegion::Bust, r, 5, t).label, fit::Label::TooTight);

  auto size = [](const char* name, fit::Label bust) {
    fit::SizeLabels s;
    s.size = name;
    s.regions[0] = fit::RegionLabel{bust, "x"};
    s.regions[1] = fit::RegionLabel{fit::Label::Good, "y"};
    return s;
  };
  const auto rec = fit::recommend({size("S", fit::Label::TooTight), size("M", fit::Label::Snug), size("L", fit::Label::Good),
                                   size("XL", fit::Label::Loose)});
  EXPECT_EQ(rec.size, "L");
  EXPECT_NE(rec.reason.find("M is snug at the bust"), std::string::npos) << rec.reason;
  const auto all_tight = fit::recommend({size("S", fit::Label::TooTight), size("M", fit::Label::Snug)});
  EXPECT_EQ(all_tight.size, "M");
}

TEST(BodyRegions, LieAtTheirMeasurementLevelsOnTheDefaultBody) {
  const auto& model = body::BodyModel::shipped();
  const body::Body b = model.build(body::BodyParams{});
  const body::Measurements m = body::measure(b, model);
  const auto label = body::body_regions(b, m, model);
  int count[body::kBodyRegions] = {};
  for (int i = 0; i < b.skin.num_vertices(); ++i) {
    if (label[i] < 0) continue;
    ++count[label[i]];
    const double y = b.skin.V(i, 1);
    if (label[i] == static_cast<int>(body::Region::Bust)) {
      EXPECT_LE(std::abs(y - m.bust_level), 0.04 + 1e-12);
    }
    if (label[i] == static_cast<int>(body::Region::Waist)) {
      EXPECT_LE(std::abs(y - m.waist_level), 0.04 + 1e-12);
    }
    if (label[i] == static_cast<int>(body::Region::Hips)) {
      EXPECT_LE(std::abs(y - m.hips_level), 0.05 + 1e-12);
    }
    if (label[i] == static_cast<int>(body::Region::UpperArms)) {
      EXPECT_LT(y, b.joint("l-shoulder").y());
      EXPECT_GT(y, b.joint("l-elbow").y() - 0.05);
    }
  }
  for (int r = 0; r < body::kBodyRegions; ++r) EXPECT_GT(count[r], 100) << body::to_string(static_cast<body::Region>(r));
  EXPECT_LT(m.waist_level, m.bust_level);
}

TEST(GarmentRestShape, ShippedGarmentsHaveTheirPatternAreasHemsAndSleeveEnds) {
  for (const char* garment : {"tshirt", "dress"}) {
    const auto file = pattern_dir() / (std::string(garment) + ".json");
    const sim::Garment g = sim::make_garment(file, "M", 0.05);
    const GarmentRest r = sim::rest_shape(g, file);
    r.validate(static_cast<int>(g.welded_faces.rows()), g.welded_vertices(), garment);
    // The rest triangles keep the pattern's areas.
    double area = 0, pattern_area = 0;
    for (int f = 0; f < r.rest.rows(); ++f) area += 0.5 * (r.rest(f, 0) * r.rest(f, 3) - r.rest(f, 1) * r.rest(f, 2));
    for (const auto& p : g.pattern.panels) pattern_area += p.area();
    EXPECT_NEAR(area, pattern_area, 0.01 * pattern_area) << garment;
    int hem = 0, left = 0, right = 0;
    for (int v = 0; v < r.feature.size(); ++v) {
      hem += r.feature[v] == static_cast<int>(GarmentFeature::Hem);
      left += r.feature[v] == static_cast<int>(GarmentFeature::SleeveEndLeft);
      right += r.feature[v] == static_cast<int>(GarmentFeature::SleeveEndRight);
    }
    EXPECT_GT(hem, 10) << garment;
    if (std::string(garment) == "tshirt") {
      EXPECT_GT(left, 4);
      EXPECT_EQ(left, right);
    } else {
      EXPECT_EQ(left + right, 0);
    }
    EXPECT_EQ(r.pattern_hash, file_hash(file));
    EXPECT_TRUE(r.size_chart.contains("body_bust"));
  }
}

namespace {
/// A tiny valid rule carrying a sheet's rest shape.
learn::Rule sheet_rule(const std::string& garment, const std::string& size, const std::string& hash) {
  learn::Rule rule;
  rule.garment = garment;
  rule.size = size;
  const Sheet s = make_sheet(2, 0.1, Eigen::Matrix2d::Identity());
  const int nv = static_cast<int>(s.X.rows());
  rule.body_pca.mean = Eigen::VectorXd::Zero(6);
  rule.body_pca.basis = Eigen::MatrixXd::Identity(6, 1);
  rule.body_pca.variance = Eigen::VectorXd::Ones(1);
  rule.garment_pca.mean = Eigen::Map<const Eigen::VectorXd>(s.X.data(), 3 * nv);
  rule.garment_pca.basis = Eigen::MatrixXd::Zero(3 * nv, 1);
  rule.garment_pca.basis(0, 0) = 1;
  rule.garment_pca.variance = Eigen::VectorXd::Ones(1);
  rule.body_scale.mean = rule.garment_scale.mean = Eigen::VectorXd::Zero(1);
  rule.body_scale.scale = rule.garment_scale.scale = Eigen::VectorXd::Ones(1);
  rule.net.W1 = Eigen::MatrixXd::Zero(2, 1);
  rule.net.b1 = Eigen::VectorXd::Zero(2);
  rule.net.W2 = Eigen::MatrixXd::Zero(1, 2);
  rule.net.b2 = Eigen::VectorXd::Zero(1);
  rule.garment_faces = s.F;
  rule.garment_rest = s.rest;
  rule.garment_rest.fabric = "cotton_jersey";
  rule.garment_rest.size_chart = {{"body_bust", 88}};
  rule.garment_rest.pattern_hash = hash;
  return rule;
}
}  // namespace

TEST(GarmentRestShape, TravelsInTheRuleFile) {
  learn::Rule rule = sheet_rule("sheet", "M", "0123456789abcdef");
  const auto file = std::filesystem::temp_directory_path() / "vfit_test_rest.rule";
  learn::write_rule(file, rule);
  const learn::Rule back = learn::read_rule(file);
  EXPECT_EQ(back.garment_rest.rest, rule.garment_rest.rest);
  EXPECT_EQ(back.garment_rest.feature, rule.garment_rest.feature);
  EXPECT_EQ(back.garment_rest.stretch_weft, 90);
  EXPECT_EQ(back.garment_rest.pattern_hash, "0123456789abcdef");
  EXPECT_EQ(back.garment_rest.size_chart["body_bust"], 88);
  // A flipped rest triangle is refused when writing.
  rule.garment_rest.rest.row(0) << 0.1, 0, 0, -0.1;
  EXPECT_THROW(learn::write_rule(file, rule), InputError);
  std::filesystem::remove(file);
}

TEST(SizeRules, AFolderNeedsEverySizeOfTheGarmentTrainedOnThisPattern) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "vfit_test_size_rules";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path pattern = pattern_dir() / "tshirt.json";
  const std::string hash = file_hash(pattern);
  for (const char* size : {"S", "M", "L", "XL"}) learn::write_rule(dir / (std::string("tshirt-") + size + ".rule"), sheet_rule("tshirt", size, hash));
  EXPECT_EQ(pipeline::load_size_rules(dir, "tshirt").rules.size(), 4u);
  auto message = [&](const std::string& garment) {
    try {
      pipeline::load_size_rules(dir, garment);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // Another pattern version.
  learn::write_rule(dir / "tshirt-L.rule", sheet_rule("tshirt", "L", "ffffffffffffffff"));
  EXPECT_NE(message("tshirt").find("another version"), std::string::npos) << message("tshirt");
  // Another garment's rule under this garment's name.
  learn::write_rule(dir / "tshirt-L.rule", sheet_rule("dress", "L", hash));
  EXPECT_NE(message("tshirt").find("a rule of the dress"), std::string::npos) << message("tshirt");
  // A missing size, named in the message with its file.
  fs::remove(dir / "tshirt-L.rule");
  EXPECT_NE(message("tshirt").find("tshirt-L.rule"), std::string::npos) << message("tshirt");
  EXPECT_NE(message("tshirt").find("missing"), std::string::npos);
  // A rule without a rest shape (an older vfit's).
  learn::Rule old = sheet_rule("tshirt", "L", hash);
  old.garment_rest = GarmentRest{};
  learn::write_rule(dir / "tshirt-L.rule", old);
  EXPECT_NE(message("tshirt").find("no garment rest shape"), std::string::npos) << message("tshirt");
  fs::remove_all(dir);
}
