#include "vfit/body/body_model.hpp"
#include "vfit/core/error.hpp"
#include "vfit/core/mesh_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>

using namespace vfit;
using namespace vfit::body;
namespace fs = std::filesystem;

namespace {
const BodyModel& model() { return BodyModel::shipped(); }
double weight_of(const BodyParams& p, const std::string& name) {
  const auto w = model().target_weights(p);
  const auto& names = model().target_names();
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return w[i];
  ADD_FAILURE() << "no target " << name;
  return -1;
}
}  // namespace

TEST(BodyModel, LoadsEveryShippedTargetAndTheSkin) {
  EXPECT_EQ(model().target_names().size(), 280u);
  EXPECT_EQ(model().faces().rows(), 2 * 13378);
  EXPECT_EQ(model().faces().maxCoeff(), kSkinVertices - 1);
}

TEST(BodyModel, DefaultWeightsFollowTheDocumentedRule) {
  BodyParams p;  // fully Asian, 25 years, everything average
  EXPECT_DOUBLE_EQ(weight_of(p, "macrodetails/asian-female-young.target"), 1.0);
  EXPECT_DOUBLE_EQ(weight_of(p, "macrodetails/caucasian-female-young.target"), 0.0);
  EXPECT_DOUBLE_EQ(weight_of(p, "macrodetails/asian-female-old.target"), 0.0);
  // weight 0.75 → maxweight 0.5, averageweight 0.5; age 0.75 → old 0.5.
  p.weight = 0.75;
  p.age = 0.75;
  EXPECT_DOUBLE_EQ(weight_of(p, "macrodetails/universal-female-old-averagemuscle-maxweight.target"), 0.25);
  EXPECT_DOUBLE_EQ(weight_of(p, "macrodetails/universal-female-young-averagemuscle-averageweight.target"), 0.25);
  p.measure_slider("bust-circ") = -0.4;
  EXPECT_DOUBLE_EQ(weight_of(p, "measure/measure-bust-circ-decr.target"), 0.4);
  EXPECT_DOUBLE_EQ(weight_of(p, "measure/measure-bust-circ-incr.target"), 0.0);
}

TEST(BodyModel, BlendIsLinearInEachTargetWeight) {
  BodyParams a, b, mid;
  a.measure_slider("waist-circ") = 0.0;
  b.measure_slider("waist-circ") = 1.0;
  mid.measure_slider("waist-circ") = 0.5;
  const RowMatrixX3d Xa = model().blend_raw(a), Xb = model().blend_raw(b), Xm = model().blend_raw(mid);
  EXPECT_GT((Xb - Xa).cwiseAbs().maxCoeff(), 1e-3);  // the slider does something
  EXPECT_LT((Xm - 0.5 * (Xa + Xb)).cwiseAbs().maxCoeff(), 1e-6);
  // Two sliders superpose.
  BodyParams c = b;
  c.measure_slider("hips-circ") = 1.0;
  BodyParams h;
  h.measure_slider("hips-circ") = 1.0;
  const RowMatrixX3d Xc = model().blend_raw(c), Xh = model().blend_raw(h);
  EXPECT_LT((Xc - (Xb + Xh - Xa)).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(BodyModel, ZeroTargetsAreTheIdentity) {
  // With every macro weight on the empty average targets and the ethnic targets cancelled by
  // construction, the blend reduces to base + the active ethnic target only.
  BodyParams p;
  const RowMatrixX3d X = model().blend_raw(p);
  BodyParams q = p;
  q.muscle = 0.5;  // averagemuscle-averageweight is an empty (zero) target: no change
  EXPECT_EQ((model().blend_raw(q) - X).cwiseAbs().maxCoeff(), 0.0);
  // All measurement sliders at 0 contribute nothing.
  for (auto& m : q.measure) m = 0.0;
  EXPECT_EQ((model().blend_raw(q) - X).cwiseAbs().maxCoeff(), 0.0);
}

TEST(BodyModel, DefaultAdultFemaleHeightMatchesTheReference) {
  // data/makehuman/README.md: default female with the 1/3 ethnic mix is 1.590 m (independent
  // implementation of the same rule).
  BodyParams p;
  p.african = p.asian = p.caucasian = 1.0 / 3.0;
  const Body b = model().build(p);
  const auto [lo, hi] = bounding_box(b.skin.V);
  EXPECT_NEAR(hi.y() - lo.y(), 1.590, 0.003);
  EXPECT_NEAR(lo.y(), 0.0, 1e-12);  // feet on the ground plane
  // The height slider ends quoted there: 0.0 → 1.223 m, 1.0 → 2.312 m.
  p.height = 0.0;
  EXPECT_NEAR(bounding_box(model().build(p).skin.V).second.y(), 1.223, 0.003);
  p.height = 1.0;
  EXPECT_NEAR(bounding_box(model().build(p).skin.V).second.y(), 2.312, 0.003);
}

TEST(BodyModel, JointsAreInsideTheBodyAndMirrored) {
  const Body b = model().build({});
  for (const char* j : {"l-shoulder", "r-shoulder", "l-elbow", "l-hand", "neck", "pelvis", "l-knee", "l-upper-leg"})
    EXPECT_TRUE(b.joints.count(j)) << j;
  EXPECT_GT(b.joint("l-shoulder").x(), 0.1);  // +X is the character's left
  EXPECT_NEAR(b.joint("l-shoulder").x(), -b.joint("r-shoulder").x(), 1e-3);
  EXPECT_GT(b.joint("neck").y(), b.joint("pelvis").y());
  EXPECT_THROW(b.joint("tail"), InputError);
}

TEST(BodyModel, SliderValidationNamesTheSlider) {
  BodyParams p;
  p.weight = 1.5;
  try {
    model().build(p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("weight"), std::string::npos);
  }
  p = {};
  p.age = 0.2;  // child ages need targets that are not shipped
  EXPECT_THROW(model().build(p), InputError);
  EXPECT_THROW(body_params_from_json({{"wieght", 0.5}}), InputError);
}

TEST(BodyModel, BodyFilesOfWrongTopologyAreRejected) {
  const fs::path dir = fs::temp_directory_path() / ("vfit_body_" + std::to_string(::getpid()));
  const Body b = model().build({});
  write_mesh(dir / "ok.ply", b.skin);
  const TriMesh back = read_body_mesh(dir / "ok.ply");
  EXPECT_LT((back.V - b.skin.V).cwiseAbs().maxCoeff(), 1e-6);
  TriMesh cut = b.skin;
  cut.F.conservativeResize(cut.F.rows() - 10, 3);
  write_mesh(dir / "cut.obj", cut);
  try {
    read_body_mesh(dir / "cut.obj");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cut.obj"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("hm08"), std::string::npos);
  }
}
