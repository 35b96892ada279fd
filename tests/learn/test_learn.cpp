#include "vfit/core/error.hpp"
#include "vfit/learn/mlp.hpp"
#include "vfit/learn/pca.hpp"
#include "vfit/learn/rule.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>

#include <filesystem>
#include <fstream>
#include <random>

using namespace vfit;
using namespace vfit::learn;
namespace fs = std::filesystem;

namespace {
/// N samples of dimension D lying near a rank-r subspace, seeded.
Eigen::MatrixXd low_rank(int n, int d, int r, unsigned seed, double noise = 0.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, 1);
  Eigen::MatrixXd A(n, r), B(r, d), N(n, d);
  for (auto* M : {&A, &B, &N})
    for (Eigen::Index j = 0; j < M->cols(); ++j)
      for (Eigen::Index i = 0; i < M->rows(); ++i) (*M)(i, j) = g(rng);
  return A * B + noise * N;
}
double reconstruction_error(const Pca& p, const Eigen::MatrixXd& X) {
  double e = 0;
  for (Eigen::Index i = 0; i < X.rows(); ++i) e += (p.reconstruct(p.project(X.row(i).transpose())) - X.row(i).transpose()).squaredNorm();
  return e;
}
}  // namespace

TEST(Pca, ErrorFallsWithComponentsAndVanishesAtFullRank) {
  const Eigen::MatrixXd X = low_rank(30, 120, 8, 1, 0.05);
  double prev = 1e30;
  for (int k : {1, 2, 4, 8, 16}) {
    const double e = reconstruction_error(fit_pca(X, k), X);
    EXPECT_LT(e, prev) << k;
    prev = e;
  }
  // Full rank of the centred data (N − 1 directions): exact.
  const Pca full = fit_pca(X, 29);
  EXPECT_LT(reconstruction_error(full, X), 1e-16 * X.squaredNorm() + 1e-18);
  EXPECT_NEAR(full.explained(), 1.0, 1e-9);
  // Orthonormal basis, decreasing variances.
  EXPECT_LT((full.basis.transpose() * full.basis - Eigen::MatrixXd::Identity(29, 29)).norm(), 1e-8);
  for (int i = 1; i < 29; ++i) EXPECT_GE(full.variance(i - 1), full.variance(i));
  EXPECT_THROW(fit_pca(X, 31), InputError);
}

namespace {
/// mlp_loss's gradient of the trained parameters against central differences (step 1e-6).
void expect_gradient_matches_fd(const Mlp& net, const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y) {
  Eigen::VectorXd g;
  mlp_loss(net, X, Y, 0.01, &g);
  const Eigen::VectorXd t = net.parameters();
  ASSERT_EQ(t.size(), g.size());
  Mlp probe = net;
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    Eigen::VectorXd a = t, b = t;
    a(i) += 1e-6;
    b(i) -= 1e-6;
    probe.set_parameters(a);
    const double la = mlp_loss(probe, X, Y, 0.01);
    probe.set_parameters(b);
    const double lb = mlp_loss(probe, X, Y, 0.01);
    EXPECT_NEAR(g(i), (la - lb) / 2e-6, 1e-6 * (1 + std::abs(g(i)))) << i;
  }
}
}  // namespace

TEST(Mlp, BackpropagationMatchesFiniteDifferences) {
  const Mlp net = make_mlp(5, 7, 3, 42);
  const Eigen::MatrixXd X = low_rank(11, 5, 5, 2), Y = low_rank(11, 3, 3, 3);
  expect_gradient_matches_fd(net, X, Y);
}

// Skip-layer connections: the fixed linear part W0·x adds to the output, the gradient of the
// trained parameters stays exact (finite differences), and a network whose hidden layer is
// silent (W2 = 0) is exactly its linear part.
TEST(Mlp, SkipLayerAddsTheLinearMapAndKeepsTheGradientExact) {
  Mlp net = make_mlp(5, 7, 3, 42);
  const Eigen::MatrixXd X = low_rank(11, 5, 5, 2), Y = low_rank(11, 3, 3, 3);
  const Eigen::MatrixXd before = net.evaluate(X);
  net.W0 = low_rank(3, 5, 3, 9);
  EXPECT_LT((net.evaluate(X) - before - X * net.W0.transpose()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((net(X.row(3).transpose()) - net.evaluate(X).row(3).transpose()).cwiseAbs().maxCoeff(), 1e-12);
  expect_gradient_matches_fd(net, X, Y);
  net.W2.setZero();
  net.b2 = Eigen::Vector3d(0.1, -0.2, 0.3);
  EXPECT_LT((net.evaluate(X) - ((X * net.W0.transpose()).rowwise() + net.b2.transpose())).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Mlp, TheAverageOfNetworksIsOneNetworkWhoseOutputIsTheMeanOfTheirs) {
  const Eigen::MatrixXd X = low_rank(9, 5, 5, 4);
  const Eigen::MatrixXd W0 = low_rank(3, 5, 3, 6);
  std::vector<Mlp> nets;
  for (int k = 0; k < 3; ++k) {
    nets.push_back(make_mlp(5, 4 + k, 3, 20 + k));  // hidden sizes 4, 5, 6
    nets.back().b1.setConstant(0.1 * k);
    nets.back().b2 = Eigen::Vector3d(k, -k, 0.5 * k);
    nets.back().W0 = W0;
  }
  const Mlp a = average_networks(nets);
  EXPECT_EQ(a.hidden(), 15);
  EXPECT_EQ(a.inputs(), 5);
  EXPECT_EQ(a.outputs(), 3);
  const Eigen::MatrixXd mean = (nets[0].evaluate(X) + nets[1].evaluate(X) + nets[2].evaluate(X)) / 3;
  EXPECT_LT((a.evaluate(X) - mean).cwiseAbs().maxCoeff(), 1e-12);
  // One network is its own average.
  EXPECT_LT((average_networks({nets[1]}).evaluate(X) - nets[1].evaluate(X)).cwiseAbs().maxCoeff(), 1e-15);
  // Members must agree in shape and skip layer.
  EXPECT_THROW(average_networks({}), InputError);
  std::vector<Mlp> other = nets;
  other[2].W0(0, 0) += 1e-3;
  EXPECT_THROW(average_networks(other), InputError);
  other = nets;
  other[1] = make_mlp(5, 4, 2, 3);
  EXPECT_THROW(average_networks(other), InputError);
}

TEST(Mlp, FitsAPlantedSmoothFunctionAndIsDeterministic) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::MatrixXd X(200, 2), Y(200, 1);
  for (int i = 0; i < 200; ++i) {
    X(i, 0) = u(rng);
    X(i, 1) = u(rng);
    Y(i, 0) = std::sin(2 * X(i, 0)) * std::cos(X(i, 1));
  }
  TrainOptions o;
  o.decay = 1e-5;
  o.learning_rate = 1e-2;
  Mlp a = make_mlp(2, 16, 1, 9), b = make_mlp(2, 16, 1, 9);
  const TrainReport r = train_mlp(a, X, Y, o);
  train_mlp(b, X, Y, o);
  EXPECT_EQ(a.parameters(), b.parameters());  // same seed, same result
  const double rms = std::sqrt((a.evaluate(X) - Y).squaredNorm() / 200);
  EXPECT_LT(rms, 0.03) << "epochs " << r.epochs;
  const double baseline = std::sqrt((Y.array() - Y.mean()).square().sum() / 200);
  EXPECT_LT(rms, 0.1 * baseline);
}

namespace {
Rule small_rule() {
  Rule r;
  r.garment = "tshirt";
  r.size = "XL";
  const Eigen::MatrixXd bodies = low_rank(12, 30, 4, 7), garments = low_rank(12, 24, 3, 8);
  r.body_pca = fit_pca(bodies, 4);
  r.garment_pca = fit_pca(garments, 3);
  Eigen::MatrixXd cb(12, 4), cg(12, 3);
  for (int i = 0; i < 12; ++i) {
    cb.row(i) = r.body_pca.project(bodies.row(i).transpose()).transpose();
    cg.row(i) = r.garment_pca.project(garments.row(i).transpose()).transpose();
  }
  r.body_scale = fit_standardizer(cb);
  r.garment_scale = fit_standardizer(cg);
  r.net = make_mlp(4, 5, 3, 1);
  train_mlp(r.net, r.body_scale.apply(cb), r.garment_scale.apply(cg), {200});
  r.net.W0 = low_rank(3, 4, 3, 11);  // skip-layer weights (mlp.hpp), stored since version 2
  r.garment_faces.resize(2, 3);
  r.garment_faces << 0, 1, 2, 2, 3, 4;
  return r;
}
fs::path tmp(const std::string& name) { return fs::temp_directory_path() / ("vfit_rule_" + std::to_string(::getpid()) + name); }
}  // namespace

TEST(Rule, RoundTripsBitExactlyAndPredictsTheSame) {
  Rule r = small_rule();
  r.prepare();
  write_rule(tmp("a.rule"), r);
  const Rule back = read_rule(tmp("a.rule"));
  write_rule(tmp("b.rule"), back);
  std::ifstream fa(tmp("a.rule"), std::ios::binary), fb(tmp("b.rule"), std::ios::binary);
  const std::string a((std::istreambuf_iterator<char>(fa)), {}), b((std::istreambuf_iterator<char>(fb)), {});
  EXPECT_EQ(a, b);
  EXPECT_EQ(back.garment, "tshirt");
  EXPECT_EQ(back.net.parameters(), r.net.parameters());
  EXPECT_EQ(back.net.W0, r.net.W0);
  const RowMatrixX3d body = Eigen::Map<const RowMatrixX3d>(r.body_pca.mean.data(), 10, 3);
  EXPECT_EQ(back.predict(body), r.predict(body));
  // At the body PCA mean the body coefficients are 0: the garment is the garment PCA's
  // reconstruction of the network's output for the standardised zero coefficients.
  const Eigen::RowVectorXd c0 = Eigen::RowVectorXd::Zero(r.body_pca.components());
  const Eigen::RowVectorXd gc = r.garment_scale.invert(r.net.evaluate(r.body_scale.apply(c0)));
  const Eigen::VectorXd y = r.garment_pca.reconstruct(gc.transpose());
  EXPECT_LT((Eigen::Map<const RowMatrixX3d>(y.data(), 8, 3) - r.predict(body)).cwiseAbs().maxCoeff(), 1e-6);  // r is prepared: the float path
  // The single-precision path agrees with the double one to float rounding, a hundred times
  // finer than the change the bump makes.
  Rule plain = small_rule();
  const RowMatrixX3d bumped = body.array() + 0.01;
  EXPECT_LT((plain.predict(bumped) - r.predict(bumped)).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_GT((r.predict(bumped) - r.predict(body)).cwiseAbs().maxCoeff(), 1e-3);
}

// A version-1 file (written before the skip-layer weights existed) is still read, as a network
// without them: made here from a version-2 file of a rule without skip weights by dropping the
// empty W0 field, setting the version to 1 and recomputing the FNV-1a checksum.
TEST(Rule, ReadsVersionOneFilesWithoutSkipLayerWeights) {
  Rule r = small_rule();
  r.net.W0.resize(0, 0);
  write_rule(tmp("v2.rule"), r);
  std::ifstream f(tmp("v2.rule"), std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(f)), {});
  const size_t faces = 16 + 4 * static_cast<size_t>(r.garment_faces.size());
  // Version 3's garment rest shape (its metadata JSON, then two arrays) follows the faces.
  const size_t tail = bytes.rfind("{\"fabric\"") - 8;
  ASSERT_LT(tail, bytes.size());
  const size_t w0 = tail - faces - 16;
  std::uint64_t rows = 1, cols = 1;
  std::memcpy(&rows, bytes.data() + w0, 8);
  std::memcpy(&cols, bytes.data() + w0 + 8, 8);
  ASSERT_EQ(rows, 0u);
  ASSERT_EQ(cols, 0u);
  std::string v1 = bytes.substr(0, w0) + bytes.substr(w0 + 16, faces);
  const std::uint32_t one = 1;
  std::memcpy(v1.data() + 8, &one, 4);
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : v1) h = (h ^ c) * 1099511628211ull;
  v1.append(reinterpret_cast<const char*>(&h), 8);
  std::ofstream(tmp("v1.rule"), std::ios::binary) << v1;
  const Rule back = read_rule(tmp("v1.rule"));
  EXPECT_EQ(back.net.W0.size(), 0);
  const RowMatrixX3d body = Eigen::Map<const RowMatrixX3d>(r.body_pca.mean.data(), 10, 3);
  EXPECT_EQ(back.predict(body), read_rule(tmp("v2.rule")).predict(body));
  // A version this vfit does not know is refused.
  const std::uint32_t four = 4;
  std::memcpy(v1.data() + 8, &four, 4);
  std::ofstream(tmp("v4.rule"), std::ios::binary) << v1;
  EXPECT_THROW(read_rule(tmp("v4.rule")), InputError);
}

// A rule whose face list holds a negative index (once a crash in the refinement) is refused.
TEST(Rule, NegativeFaceIndicesAreRejected) {
  Rule r = small_rule();
  r.garment_faces(1, 2) = -1;
  EXPECT_THROW(r.validate("x.rule"), InputError);
  EXPECT_THROW(write_rule(tmp("neg.rule"), r), InputError);
  r.garment_faces(1, 2) = std::numeric_limits<int>::min();
  EXPECT_THROW(r.validate("x.rule"), InputError);
}

TEST(Rule, CorruptedTruncatedAndMismatchedInputsAreRejected) {
  const Rule r = small_rule();
  write_rule(tmp("c.rule"), r);
  std::string bytes;
  {
    std::ifstream f(tmp("c.rule"), std::ios::binary);
    bytes.assign((std::istreambuf_iterator<char>(f)), {});
  }
  auto expect_error = [&](const std::string& data, const std::string& needle) {
    std::ofstream(tmp("bad.rule"), std::ios::binary) << data;
    try {
      read_rule(tmp("bad.rule"));
      ADD_FAILURE() << "accepted: " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.rule"), std::string::npos);
    }
  };
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x5a;
  expect_error(flipped, "checksum");
  expect_error(bytes.substr(0, bytes.size() / 3), "");  // truncated: checksum or truncation
  expect_error("not a rule at all, just text", "not a vfit rule");
  // A body of the wrong size.
  EXPECT_THROW(r.predict(RowMatrixX3d::Zero(11, 3)), InputError);
  RowMatrixX3d nan_body = RowMatrixX3d::Zero(10, 3);
  nan_body(3, 1) = std::nan("");
  EXPECT_THROW(r.predict(nan_body), InputError);
}
