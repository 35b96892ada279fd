#include "vfit/body/body_dataset.hpp"
#include "vfit/body/body_shape.hpp"
#include "vfit/core/atomic_file.hpp"
#include "vfit/core/error.hpp"
#include "vfit/core/npy.hpp"
#include "vfit/core/sidecar.hpp"
#include "vfit/pipeline/drape_dataset.hpp"
#include "vfit/pipeline/metrics.hpp"
#include "vfit/pipeline/train_rule.hpp"

#include <gtest/gtest.h>

#include <random>
#include <unistd.h>

using namespace vfit;
namespace fs = std::filesystem;

TEST(Metrics, ShapeAndPositionErrorsOfAKnownDisplacement) {
  RowMatrixX3d a(3, 3), b(3, 3);
  a << 0, 0, 0, 1, 2, 0, 0, 1, 1;
  b = a;
  b.row(0) += Eigen::RowVector3d(0.3, 0.4, 0);  // 0.5 away
  b.row(1) += Eigen::RowVector3d(0, 0.25, 0);   // the highest vertex, 0.25 higher
  EXPECT_NEAR(pipeline::shape_error(pipeline::flat(a), pipeline::flat(b)), (0.5 + 0.25) / 3, 1e-12);
  EXPECT_NEAR(pipeline::position_error(pipeline::flat(a), pipeline::flat(b)), 0.25, 1e-12);
  EXPECT_THROW(pipeline::shape_error(pipeline::flat(a), pipeline::flat(b.topRows(2))), InputError);
}

namespace {
/// A planted dataset: bodies vary along 3 latent parameters; each garment is a smooth nonlinear
/// function of them. 30 training and 10 test rows.
pipeline::DrapeDataset planted() {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0, 1);
  std::uniform_real_distribution<double> u(-1, 1);
  const int N = 40, Db = 3 * 100, Dg = 3 * 50;
  Eigen::MatrixXd Ub(3, Db), Ug(4, Dg);
  for (int i = 0; i < Ub.size(); ++i) Ub.data()[i] = 0.01 * n(rng);
  for (int i = 0; i < Ug.size(); ++i) Ug.data()[i] = 0.01 * n(rng);
  pipeline::DrapeDataset d;
  d.garment = {{"garment", "planted"}, {"size", "M"}};
  d.bodies.resize(N, Db);
  d.garments.resize(N, Dg);
  for (int k = 0; k < N; ++k) {
    const Eigen::Vector3d z(u(rng), u(rng), u(rng));
    d.bodies.row(k) = (z.transpose() * Ub).array() + 1.0;
    const Eigen::Vector4d g(std::tanh(2 * z[0]), z[1] * z[2], std::sin(2 * z[2]), z[0] * z[0]);
    d.garments.row(k) = (g.transpose() * Ug).array() + 0.5;
    pipeline::DrapeRecord r;
    r.id = std::to_string(k).insert(0, 1, 'b');  // not "b" + …: GCC 12 warns falsely (-Wrestrict)
    r.split = k < 30 ? "train" : "test";
    r.size_class = std::string(1, "SML"[k % 3]);
    r.status = "ok";
    d.rows.push_back(r);
  }
  d.faces.resize(1, 3);
  d.faces << 0, 1, 2;
  return d;
}
/// Components and a cross-validation grid for the planted datasets' 3 latent parameters.
pipeline::TrainRuleOptions small_training() {
  pipeline::TrainRuleOptions o;
  o.body_components = 5;
  o.garment_components = 4;
  o.hidden = {8, 16};
  o.decay = {1e-3, 1e-2};
  return o;
}
}  // namespace

TEST(TrainRule, TheMlpLearnsAPlantedMapAndTheBaselinesAreOrdered) {
  const auto d = planted();
  const pipeline::TrainRuleOptions o = small_training();
  const auto t = pipeline::train_rule(d, o);
  const auto& m = t.report.methods;
  ASSERT_EQ(m.size(), 5u);
  auto err = [&](const std::string& name) {
    for (const auto& e : m)
      if (e.method == name) return e.mean_shape();
    return -1.0;
  };
  EXPECT_EQ(t.report.n_train, 30);
  EXPECT_EQ(t.report.n_test, 10);
  EXPECT_GT(t.report.garment_explained, 0.999);  // 4 latent directions, 4 components
  EXPECT_LT(err("pca_floor"), 1e-9);
  EXPECT_LT(err("mlp"), 0.5 * err("mean"));
  EXPECT_LT(err("mlp"), err("nearest"));
  for (const auto& e : m) EXPECT_GE(e.mean_shape(), err("pca_floor") - 1e-12) << e.method;
  // Deterministic: the same data and seed give the same weights.
  const auto t2 = pipeline::train_rule(d, o);
  EXPECT_EQ(t.rule.net.parameters(), t2.rule.net.parameters());
}

TEST(TrainRule, TheHiddenLayerStaysSilentWhenNoNetworkBeatsRidgeInCrossValidation) {
  // Garments a linear function of the bodies plus noise: the hidden layer can only fit the noise,
  // so the cross-validation keeps the ridge map, and the rule then predicts exactly what ridge does.
  auto d = planted();
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0, 1);
  const Eigen::MatrixXd A = Eigen::MatrixXd::NullaryExpr(d.bodies.cols(), d.garments.cols(), [&] { return 0.05 * n(rng); });
  d.garments = (d.bodies.rowwise() - d.bodies.colwise().mean()) * A;
  for (Eigen::Index i = 0; i < d.garments.size(); ++i) d.garments.data()[i] += 0.5 + 1e-5 * n(rng);
  const pipeline::TrainRuleOptions o = small_training();
  const auto t = pipeline::train_rule(d, o);
  double best_net = 1e9;
  for (const auto& c : t.report.cv) best_net = std::min(best_net, c.shape_mm);
  ASSERT_GT(t.report.ridge_cv_mm, 0.0);
  EXPECT_EQ(t.report.hidden_silent, !(best_net < t.report.ridge_cv_mm));
  ASSERT_TRUE(t.report.hidden_silent) << "networks " << best_net << " mm, ridge " << t.report.ridge_cv_mm << " mm";
  EXPECT_EQ(t.report.epochs, 0);
  EXPECT_TRUE(t.rule.net.W2.isZero());
  double mlp = -1, ridge = -2;
  for (const auto& e : t.report.methods) {
    if (e.method == "mlp") mlp = e.mean_shape();
    if (e.method == "ridge") ridge = e.mean_shape();
  }
  EXPECT_NEAR(mlp, ridge, 1e-4 * ridge);  // the rule evaluates in single precision (Rule::prepare)
  // The planted nonlinear map of the test above: a network beats ridge there and is trained.
  const auto nl = pipeline::train_rule(planted(), o);
  EXPECT_FALSE(nl.report.hidden_silent);
  EXPECT_GT(nl.report.epochs, 0);
}

TEST(TrainRule, TooFewTrainingDrapesAreRefused) {
  auto d = planted();
  for (auto& r : d.rows) r.split = "test";
  d.rows[0].split = d.rows[1].split = "train";
  EXPECT_THROW(pipeline::train_rule(d), InputError);
}

TEST(DrapeDataset, ADrapeWithAGarmentEdgeThroughTheBodyIsNotUsable) {
  // A drape at rest, sewn, no vertex inside: usable, unless an edge passes through the body.
  sim::DrapeResult d;
  d.converged = true;
  d.penetrations = 0;
  d.max_seam_gap = 0.0001;
  pipeline::DatasetOptions opt;
  EXPECT_EQ(pipeline::judge_drape(d, opt).first, "ok");
  d.edges_through = 2;
  const auto [status, reason] = pipeline::judge_drape(d, opt);
  EXPECT_EQ(status, "edges_through");
  EXPECT_NE(reason.find("2 garment edges through the body"), std::string::npos) << reason;
  opt.accept_edges_through = 2;
  EXPECT_EQ(pipeline::judge_drape(d, opt).first, "ok");
  // The checks come in order: rest, vertices inside, edges through, seams.
  d.max_seam_gap = 0.01;
  EXPECT_EQ(pipeline::judge_drape(d, opt).first, "seams_open");
  d.edges_through = 3;
  EXPECT_EQ(pipeline::judge_drape(d, opt).first, "edges_through");
  d.penetrations = 1;
  EXPECT_EQ(pipeline::judge_drape(d, opt).first, "penetrating");
  d.converged = false;
  EXPECT_EQ(pipeline::judge_drape(d, opt).first, "not_at_rest");
  // The reason names the stage that did not settle: the fine relaxation, or — a continued drape's
  // fine relaxation at rest — its coarse stage (it was once reported as the fine relaxation's).
  d.coarse_vertices = 900;
  d.draping.simulated_time = 20;
  d.draping.window_speed = 0.00106;
  d.fine.simulated_time = 10;
  d.fine.window_speed = 0.0015;
  d.fine.converged = false;
  EXPECT_NE(pipeline::judge_drape(d, opt).second.find("after 10.0 s of fine relaxation"), std::string::npos);
  d.fine.converged = true;
  const auto [coarse_status, coarse_reason] = pipeline::judge_drape(d, opt);
  EXPECT_EQ(coarse_status, "not_at_rest");
  EXPECT_NE(coarse_reason.find("coarse drape not at rest after 20.0 s (window speed 1.06 mm/s)"), std::string::npos) << coarse_reason;
}

namespace {
/// A three-body dataset written under a fresh `root` (removed first), and options that drape an
/// 7 cm T-shirt M on it into root/drapes, one thread, on a short continuation schedule.
std::pair<body::BodyDataset, pipeline::DatasetOptions> small_dataset(const fs::path& root) {
  fs::remove_all(root);
  body::BodyDatasetOptions bo;
  bo.per_class = 1;
  bo.test_per_class = 0;
  const auto bodies = body::generate_body_dataset(bo);
  body::write_body_dataset(bodies, root / "bodies");
  pipeline::DatasetOptions o;
  o.pattern = fs::path(VFIT_SOURCE_DIR) / "patterns" / "tshirt.json";
  o.size = "M";
  o.bodies = root / "bodies";
  o.output = root / "drapes";
  o.edge_length = 0.07;  // at 8 cm the reference T-shirt ends with a vertex inside the body (since B's relaxed calibration)
  o.threads = 1;
  o.drape.continuation.stages = 4;
  o.drape.continuation.settle_time = 0.5;
  return {bodies, o};
}
}  // namespace

TEST(DrapeDataset, AResumedRunSkipsFinishedDrapesAndRedoesTheRestIdentically) {
  const fs::path root = fs::temp_directory_path() / ("vfit_test_dataset_" + std::to_string(::getpid()));
  auto [bodies, o] = small_dataset(root);
  o.only = {bodies.bodies[0].id, bodies.bodies[1].id};  // the reference drape on the default body is made once
  const auto first = pipeline::run_drape_dataset(o);
  ASSERT_TRUE(fs::exists(o.output / "reference" / "garment.npy"));
  // The folder names the options that made its drapes, with units.
  const auto gj = read_json(o.output / "garment.json");
  ASSERT_TRUE(gj.contains("drape_options"));
  EXPECT_EQ(gj["drape_options"]["continuation"]["stages"], 4);
  EXPECT_DOUBLE_EQ(gj["drape_options"]["continuation"]["settle_time_s"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(gj["drape_options"]["sim"]["dt_s"].get<double>(), o.drape.sim.dt);
  EXPECT_EQ(read_json(o.output / "reference" / "garment.json")["drape_options"], gj["drape_options"]);
  EXPECT_EQ(first.ran, 2);
  EXPECT_EQ(first.skipped, 0);
  const std::string id = bodies.bodies[1].id;
  const fs::path npy = o.output / "drapes" / (id + ".npy"), rec = o.output / "drapes" / (id + ".json");
  ASSERT_TRUE(fs::exists(rec));
  const std::string npy_before = fs::exists(npy) ? read_text(npy) : std::string();
  // "Interrupt" the run before body 1 finished: its files are gone.
  fs::remove(npy);
  fs::remove(rec);
  const auto second = pipeline::run_drape_dataset(o);
  EXPECT_EQ(second.skipped, 1);
  EXPECT_EQ(second.ran, 1);
  EXPECT_EQ(second.records[0].status, first.records[0].status);
  EXPECT_EQ(second.records[1].status, first.records[1].status);
  EXPECT_EQ(fs::exists(npy) ? read_text(npy) : std::string(), npy_before);
  // A body's drape depends on the body, the garment and the reference only: alone in another
  // folder (its own reference, made anew) it is the same, byte for byte.
  pipeline::DatasetOptions alone = o;
  alone.output = root / "alone";
  alone.only = {id};
  pipeline::run_drape_dataset(alone);
  EXPECT_EQ(read_text(alone.output / "drapes" / (id + ".npy")), npy_before);
  // No temporary files are left behind.
  for (const auto& e : fs::directory_iterator(o.output / "drapes")) EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  // Assembling needs every body of the manifest: the missing one is named.
  try {
    pipeline::assemble_drape_dataset(o.output);
    ADD_FAILURE() << "assembled with a body missing";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(bodies.bodies[2].id), std::string::npos) << e.what();
  }
  // Drapes made with self-contact never join a folder made without it: the message names the setting.
  {
    pipeline::DatasetOptions sc = o;
    sc.drape.sim.self_contact = true;
    try {
      pipeline::run_drape_dataset(sc);
      ADD_FAILURE() << "self-contact drapes joined a folder made without";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("self_contact"), std::string::npos) << e.what();
    }
  }
  // Another garment into the same folder is refused.
  o.size = "L";
  EXPECT_THROW(pipeline::run_drape_dataset(o), InputError);
  EXPECT_THROW(pipeline::read_drape_dataset(o.output), InputError);  // not assembled
  fs::remove_all(root);
}

// DatasetOptions::reference_body: the reference drape made on a body of the dataset instead of
// the model's default body. The reference's sidecar and the folder's identity name that body; its
// own drape is the reference settled again on the same body (no morph: the garment stays within a
// few centimetres of it); a folder made with another reference refuses the run, naming the
// setting; an unknown id, or one with --from-scratch, is refused before anything is written.
TEST(DrapeDataset, AReferenceOnADatasetBodyIsPartOfTheFolder) {
  const fs::path root = fs::temp_directory_path() / ("vfit_test_refbody_" + std::to_string(::getpid()));
  auto [bodies, o] = small_dataset(root);
  const std::string ref = bodies.bodies[1].id;
  o.reference_body = ref;
  o.only = {ref};
  const auto run = pipeline::run_drape_dataset(o);
  ASSERT_EQ(run.ran, 1);
  EXPECT_EQ(read_json(o.output / "reference" / "garment.json")["body"], ref);
  EXPECT_EQ(read_json(o.output / "garment.json")["continuation"]["reference_body"], ref);
  const auto a = read_npy_f64(o.output / "reference" / "garment.npy");
  const auto b = read_npy_f64(o.output / "drapes" / (ref + ".npy"));
  ASSERT_EQ(a.shape, b.shape);
  double largest = 0;
  for (size_t k = 0; k < a.data.size(); ++k) largest = std::max(largest, std::abs(a.data[k] - b.data[k]));
  EXPECT_LT(largest, 0.05) << "m: the drape on the reference body left its reference";
  // The same folder with the default reference is refused, naming the setting.
  pipeline::DatasetOptions def = o;
  def.reference_body.clear();
  try {
    pipeline::run_drape_dataset(def);
    ADD_FAILURE() << "a default-reference run joined a folder made on " << ref;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("reference_body"), std::string::npos) << e.what();
  }
  // Bad requests write nothing.
  pipeline::DatasetOptions bad = o;
  bad.output = root / "bad";
  bad.reference_body = "body_999";
  EXPECT_THROW(pipeline::run_drape_dataset(bad), InputError);
  bad.reference_body = ref;
  bad.from_scratch = true;
  EXPECT_THROW(pipeline::run_drape_dataset(bad), InputError);
  EXPECT_FALSE(fs::exists(bad.output));
  fs::remove_all(root);
}

#include "vfit/body/body_model.hpp"
#include "vfit/core/paths.hpp"
#include "vfit/pipeline/upsample.hpp"
#include "vfit/refine/refiner.hpp"
#include "vfit/sim/collider.hpp"
#include "vfit/sim/drape.hpp"
#include "vfit/sim/placement.hpp"

TEST(Upsample, RowsAreConvexWeightsThatReproduceTheFinePatternFromTheCoarseOne) {
  const auto coarse = sim::make_garment(pattern_dir() / "tshirt.json", "M", 0.06);
  const auto fine = sim::make_garment(pattern_dir() / "tshirt.json", "M", 0.03);
  const auto U = pipeline::upsampling_matrix(coarse, fine);
  ASSERT_EQ(U.rows(), fine.rest.rows());
  ASSERT_EQ(U.cols(), coarse.rest.rows());
  const Eigen::VectorXd sums = U * Eigen::VectorXd::Ones(U.cols());
  EXPECT_LT((sums.array() - 1).abs().maxCoeff(), 1e-12);
  EXPECT_GE(Eigen::MatrixXd(U).minCoeff(), 0.0);
  // Interpolating the coarse material coordinates lands each fine vertex where it is, except just
  // outside the coarse outline (a few mm at 6 cm edges).
  const RowMatrixX3d X = pipeline::upsample(U, coarse.rest);
  const Eigen::VectorXd err = (X - fine.rest).rowwise().norm();
  EXPECT_LT(err.mean(), 1e-3);
  EXPECT_LT(err.maxCoeff(), 0.01);
}

TEST(Refiner, TheTwoLevelVariantRemovesPenetrationsOfAFineGarment) {
  const auto coarse = sim::make_garment(pattern_dir() / "tshirt.json", "S", 0.08);
  const auto fine = sim::make_garment(pattern_dir() / "tshirt.json", "S", 0.03);
  const auto U = pipeline::upsampling_matrix(coarse, fine);
  const body::Body b = body::BodyModel::shipped().build(body::BodyParams{});
  // The placed garment, squeezed 35 % towards the body axis: much of it ends inside the body.
  RowMatrixX3d Y = sim::place_garment(fine, body::body_shape(b));
  const Eigen::RowVector3d axis = b.joint("pelvis").transpose();
  for (int i = 0; i < Y.rows(); ++i) {
    Y(i, 0) = axis[0] + 0.65 * (Y(i, 0) - axis[0]);
    Y(i, 2) = axis[2] + 0.65 * (Y(i, 2) - axis[2]);
  }
  const sim::MeshCollider collider(b.skin);
  const int before = sim::count_penetrations(Y, collider);
  ASSERT_GT(before, 100);
  refine::Refiner two_level(fine.faces, b.skin.F, {}, &U);
  const auto r = two_level.refine(b.skin.V, Y);
  EXPECT_EQ(sim::count_penetrations(r.garment, collider), 0) << before << " inside before";
  EXPECT_GT(r.projected, 0);
  EXPECT_TRUE(r.garment.allFinite());
  // The coarse space must fit the garment.
  EXPECT_THROW(refine::Refiner(coarse.faces, b.skin.F, {}, &U), InputError);
}

#include "vfit/core/sidecar.hpp"
#include "vfit/pipeline/table1.hpp"

TEST(Table1, TheOriginalsFiguresComeFromTheDataFileKeyedByGarmentAndSize) {
  const auto xl = pipeline::original_figures("tshirt", "XL");
  ASSERT_TRUE(xl.has_value());
  EXPECT_DOUBLE_EQ(xl->shape_error_mm, 13.7);
  EXPECT_DOUBLE_EQ(xl->refine_time_s, 0.327);
  const auto m = pipeline::original_figures("dress", "M");
  ASSERT_TRUE(m.has_value());
  EXPECT_DOUBLE_EQ(m->position_error_mm, 0.99);
  EXPECT_DOUBLE_EQ(m->predict_time_s, 0.004);
  // Sizes and garments the original did not report have no figures (not another size's).
  EXPECT_FALSE(pipeline::original_figures("dress", "L").has_value());
  EXPECT_FALSE(pipeline::original_figures("skirt", "M").has_value());
  EXPECT_EQ(pipeline::garment_label("tshirt", "XL"), "T-shirt XL");
  EXPECT_EQ(pipeline::garment_label("skirt", "S"), "skirt S");
  // A malformed row is refused with the file, the field and the value.
  const fs::path bad = fs::temp_directory_path() / ("vfit_original_" + std::to_string(::getpid()) + ".json");
  write_json_atomic(bad, {{"rows", {{{"garment", "dress"}, {"size", "M"}, {"vertices", 19000}, {"predict_time_s", -1},
                                      {"refine_time_s", 0.3}, {"position_error_mm", 1}, {"shape_error_mm", 2}}}}});
  try {
    pipeline::original_figures("dress", "M", bad);
    ADD_FAILURE() << "accepted a negative time";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rows[0].predict_time_s = -1: allowed 0 to"), std::string::npos) << e.what();
  }
  fs::remove(bad);
}
