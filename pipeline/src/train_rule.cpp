#include "vfit/pipeline/train_rule.hpp"

#include "vfit/core/error.hpp"
#include "vfit/core/paths.hpp"
#include "vfit/pipeline/metrics.hpp"
#include "vfit/sim/garment.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <iomanip>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>

namespace vfit::pipeline {

using Eigen::MatrixXd;
using Eigen::VectorXd;
namespace fs = std::filesystem;

GarmentRest dataset_garment_rest(const DrapeDataset& d) {
  const auto& g = d.garment;
  if (!g.contains("pattern") || !g.contains("edge_length_m")) return {};
  fs::path pattern = g["pattern"].get<std::string>();
  if (!fs::exists(pattern) && pattern.is_relative() && fs::exists(pattern_dir() / pattern.filename()))
    pattern = pattern_dir() / pattern.filename();
  if (!fs::exists(pattern))
    throw InputError("the dataset's pattern " + g["pattern"].get<std::string>() +
                     " is not found (needed for the garment's rest shape in the rule)");
  const sim::Garment garment = sim::make_garment(pattern, g.at("size").get<std::string>(), g["edge_length_m"].get<double>());
  if (garment.welded_vertices() != d.faces.maxCoeff() + 1 || garment.welded_faces != d.faces)
    throw InputError(pattern, "the pattern no longer meshes to the dataset's garment (" + std::to_string(garment.welded_vertices()) +
                                  " vertices, the dataset has " + std::to_string(d.faces.maxCoeff() + 1) +
                                  "): the pattern changed since the drapes were made; make the dataset again");
  return sim::rest_shape(garment, pattern);
}

double MethodErrors::mean_shape() const { return shape.empty() ? 0 : VectorXd::Map(shape.data(), shape.size()).mean(); }
double MethodErrors::mean_position() const {
  return position.empty() ? 0 : VectorXd::Map(position.data(), position.size()).mean();
}
std::map<std::string, std::pair<double, double>> MethodErrors::by_class() const {
  std::map<std::string, std::pair<double, double>> sum;
  std::map<std::string, int> n;
  for (size_t i = 0; i < shape.size(); ++i) {
    sum[classes[i]].first += shape[i];
    sum[classes[i]].second += position[i];
    ++n[classes[i]];
  }
  for (auto& [c, s] : sum) s = {s.first / n[c], s.second / n[c]};
  return sum;
}

namespace {

MatrixXd take_rows(const MatrixXd& M, const std::vector<int>& rows) {
  MatrixXd out(rows.size(), M.cols());
  for (size_t i = 0; i < rows.size(); ++i) out.row(i) = M.row(rows[i]);
  return out;
}

/// Coefficients of each row of `samples` (N × D) → N × k.
MatrixXd project_rows(const learn::Pca& p, const MatrixXd& samples) {
  return (samples.rowwise() - p.mean.transpose()) * p.basis;
}

/// Ridge regression with an unpenalised bias: Y ≈ [X 1]·W.
struct Ridge {
  MatrixXd W;
  void fit(const MatrixXd& X, const MatrixXd& Y, double lambda) {
    MatrixXd A(X.rows(), X.cols() + 1);
    A << X, MatrixXd::Ones(X.rows(), 1);
    MatrixXd R = lambda * MatrixXd::Identity(A.cols(), A.cols());
    R(A.cols() - 1, A.cols() - 1) = 1e-12;
    W = (A.transpose() * A + R).ldlt().solve(A.transpose() * Y);
  }
  MatrixXd predict(const MatrixXd& X) const {
    MatrixXd A(X.rows(), X.cols() + 1);
    A << X, MatrixXd::Ones(X.rows(), 1);
    return A * W;
  }
};

/// At most n of `rows` (0: all), taking the classes in turn, each in dataset order.
std::vector<int> balanced_subset(const DrapeDataset& d, const std::vector<int>& rows, int n) {
  if (n <= 0 || n >= static_cast<int>(rows.size())) return rows;
  std::map<std::string, std::vector<int>> by_class;
  for (int r : rows) by_class[d.rows[r].size_class].push_back(r);
  std::vector<int> out;
  for (size_t k = 0; static_cast<int>(out.size()) < n; ++k)
    for (const auto& [cls, list] : by_class)
      if (k < list.size() && static_cast<int>(out.size()) < n) out.push_back(list[k]);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TrainedRule train_rule(const DrapeDataset& d, const TrainRuleOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<int> te = d.rows_of("test");
  const std::vector<int> tr = balanced_subset(d, d.rows_of("train"), o.max_training);
  const int ntr = static_cast<int>(tr.size());
  if (ntr < 3) throw InputError("train: only " + std::to_string(ntr) + " usable training drapes; at least 3 are needed");
  TrainedRule out;
  TrainReport& rep = out.report;
  rep.n_train = ntr;
  rep.n_test = static_cast<int>(te.size());

  const MatrixXd Btr = take_rows(d.bodies, tr), Gtr = take_rows(d.garments, tr);
  const int kb = std::min(o.body_components, ntr - 1), kg = std::min(o.garment_components, ntr - 1);
  learn::Rule& rule = out.rule;
  rule.garment = d.garment.at("garment").get<std::string>();
  rule.size = d.garment.at("size").get<std::string>();
  rule.body_pca = learn::fit_pca(Btr, kb);
  rule.garment_pca = learn::fit_pca(Gtr, kg);
  rule.garment_faces = d.faces;
  rule.garment_rest = dataset_garment_rest(d);
  rep.body_explained = rule.body_pca.explained();
  rep.garment_explained = rule.garment_pca.explained();
  double acc = 0;
  for (int k = 0; k < kg; ++k) {
    acc += rule.garment_pca.variance[k];
    rep.garment_explained_curve.push_back(acc / rule.garment_pca.total_variance);
  }
  const MatrixXd Cb = project_rows(rule.body_pca, Btr), Cg = project_rows(rule.garment_pca, Gtr);
  // Centred and scaled by one common factor per side (the RMS of the component spreads) rather
  // than to unit variance per component: PCA bases are orthonormal, so the network's squared error
  // is then proportional to the squared vertex error, and weak components (mostly noise) do not
  // weigh as much as the dominant ones, neither as inputs nor as outputs.
  auto common_scale = [](learn::Standardizer s) {
    const double c = std::sqrt(s.scale.array().square().mean());
    s.scale.setConstant(c > 0 ? c : 1.0);
    return s;
  };
  rule.body_scale = common_scale(learn::fit_standardizer(Cb));
  rule.garment_scale = common_scale(learn::fit_standardizer(Cg));
  const MatrixXd X = rule.body_scale.apply(Cb), Y = rule.garment_scale.apply(Cg);

  // k-fold cross-validation; the error is the mean shape error (m) of the reconstructed garments.
  const int folds = std::max(2, std::min(o.folds, ntr));
  auto cv_error = [&](const std::function<MatrixXd(const MatrixXd&, const MatrixXd&, const MatrixXd&)>& fit_predict) {
    double sum = 0;
    for (int f = 0; f < folds; ++f) {
      std::vector<int> a, b;
      for (int i = 0; i < ntr; ++i) (i % folds == f ? b : a).push_back(i);
      const MatrixXd Yhat = fit_predict(take_rows(X, a), take_rows(Y, a), take_rows(X, b));
      const MatrixXd C = rule.garment_scale.invert(Yhat);
      for (size_t j = 0; j < b.size(); ++j)
        sum += shape_error(rule.garment_pca.reconstruct(C.row(j).transpose()), Gtr.row(b[j]).transpose());
    }
    return sum / ntr;
  };
  double best_ridge = std::numeric_limits<double>::infinity();
  for (double lam : o.ridge) {
    const double e = cv_error([&](const MatrixXd& Xa, const MatrixXd& Ya, const MatrixXd& Xb) {
      Ridge r;
      r.fit(Xa, Ya, lam);
      return r.predict(Xb);
    });
    if (e < best_ridge) {
      best_ridge = e;
      rep.ridge = lam;
    }
  }
  learn::TrainOptions mo = o.mlp;
  // The network: with skip-layer connections (TrainRuleOptions::skip_layer) its linear part is
  // the ridge regression of the same rows, fixed, and its hidden layer starts silent (W2 = 0):
  // training then fits what the linear map misses, and early stopping keeps the linear map
  // where the hidden layer does not help on the held-out rows.
  auto make_net = [&](const MatrixXd& Xa, const MatrixXd& Ya, int h, std::uint64_t seed) {
    learn::Mlp net = learn::make_mlp(kb, h, kg, seed);
    if (o.skip_layer) {
      Ridge r;
      r.fit(Xa, Ya, rep.ridge);
      net.W0 = r.W.topRows(kb).transpose();
      net.b2 = r.W.row(kb).transpose();
      net.W2.setZero();
    }
    return net;
  };
  double best = std::numeric_limits<double>::infinity();
  for (int h : o.hidden)
    for (double lam : o.decay) {
      mo.decay = lam;
      const double e = cv_error([&](const MatrixXd& Xa, const MatrixXd& Ya, const MatrixXd& Xb) {
        learn::Mlp net = make_net(Xa, Ya, h, mo.seed);
        learn::train_mlp(net, Xa, Ya, mo);
        return net.evaluate(Xb);
      });
      rep.cv.push_back({h, lam, 1000 * e});
      if (e < best) {
        best = e;
        rep.hidden = h;
        rep.decay = lam;
      }
    }
  // The final network on every training body; with the skip layer, only if some network beat the
  // ridge map (its own starting point) in cross-validation, else the hidden layer stays silent.
  rep.ridge_cv_mm = 1000 * best_ridge;
  rep.hidden_silent = o.skip_layer && !(best < best_ridge);
  mo.decay = rep.decay;
  rule.net = make_net(X, Y, rep.hidden, mo.seed);
  if (!rep.hidden_silent) {
    // The average of `ensemble` networks of the chosen (H, λ), each from its own seed (its own
    // initialisation and early-stopping split), stored as one network (learn::average_networks).
    // They share the skip layer (the ridge map), so only the hidden layers' parts are averaged.
    // Measured on the full reproduction's dress M (72 training bodies, 9 test): five single
    // networks 6.31–6.77 mm shape error on the test bodies, their average 6.16 mm, ridge 6.66 mm.
    std::vector<learn::Mlp> members;
    const int m = std::max(1, o.ensemble);
    for (int k = 0; k < m; ++k) {
      learn::TrainOptions mk = mo;
      mk.seed = mo.seed + static_cast<std::uint64_t>(k);
      learn::Mlp net = make_net(X, Y, rep.hidden, mk.seed);
      rep.epochs += learn::train_mlp(net, X, Y, mk).epochs;
      members.push_back(std::move(net));
    }
    rep.epochs /= m;
    rep.ensemble = m;
    rule.net = learn::average_networks(members);
  }
  Ridge ridge;
  ridge.fit(X, Y, rep.ridge);
  rule.validate("train");
  rule.prepare();
  rep.train_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Test errors of the rule and the baselines.
  const char* names[] = {"mlp", "ridge", "nearest", "mean", "pca_floor"};
  for (const char* n : names) rep.methods.push_back({n, {}, {}, {}, {}});
  for (int i : te) {
    const VectorXd truth = d.garments.row(i).transpose();
    const VectorXd body = d.bodies.row(i).transpose();
    const RowMatrixX3d bm = Eigen::Map<const RowMatrixX3d>(body.data(), body.size() / 3, 3);
    const RowMatrixX3d pm = rule.predict(bm);
    const MatrixXd xb = rule.body_scale.apply(project_rows(rule.body_pca, body.transpose()));
    // Nearest in the body PCA coefficients (unscaled: the Euclidean shape distance, not dominated
    // by low-variance components as the standardised ones would be).
    const Eigen::RowVectorXd cb = project_rows(rule.body_pca, body.transpose()).row(0);
    int nearest = 0;
    (Cb.rowwise() - cb).rowwise().squaredNorm().minCoeff(&nearest);
    const VectorXd pred[] = {
        Eigen::Map<const VectorXd>(pm.data(), pm.size()),
        rule.garment_pca.reconstruct(rule.garment_scale.invert(ridge.predict(xb)).row(0).transpose()),
        Gtr.row(nearest).transpose(),
        rule.garment_pca.mean,
        rule.garment_pca.reconstruct(rule.garment_pca.project(truth)),
    };
    for (int m = 0; m < 5; ++m) {
      auto& e = rep.methods[m];
      e.ids.push_back(d.rows[i].id);
      e.classes.push_back(d.rows[i].size_class);
      e.shape.push_back(shape_error(pred[m], truth));
      e.position.push_back(position_error(pred[m], truth));
    }
  }
  return out;
}

nlohmann::json to_json(const TrainReport& r) {
  nlohmann::json j = {{"n_train", r.n_train},
                      {"n_test", r.n_test},
                      {"body_explained", r.body_explained},
                      {"garment_explained", r.garment_explained},
                      {"garment_explained_curve", r.garment_explained_curve},
                      {"hidden", r.hidden},
                      {"decay", r.decay},
                      {"ridge_lambda", r.ridge},
                      {"ridge_cv_shape_error_mm", r.ridge_cv_mm},
                      {"hidden_silent", r.hidden_silent},
                      {"epochs", r.epochs},
                      {"ensemble", r.ensemble},
                      {"train_time_s", r.train_time}};
  for (const auto& c : r.cv) j["cv"].push_back({{"hidden", c.hidden}, {"decay", c.decay}, {"shape_error_mm", c.shape_mm}});
  for (const auto& m : r.methods) {
    nlohmann::json mj = {{"shape_error_mm", 1000 * m.mean_shape()}, {"position_error_mm", 1000 * m.mean_position()}};
    for (const auto& [c, e] : m.by_class()) mj["by_class"][c] = {{"shape_error_mm", 1000 * e.first}, {"position_error_mm", 1000 * e.second}};
    for (size_t i = 0; i < m.ids.size(); ++i)
      mj["bodies"].push_back({{"id", m.ids[i]}, {"class", m.classes[i]}, {"shape_error_mm", 1000 * m.shape[i]},
                              {"position_error_mm", 1000 * m.position[i]}});
    j["methods"][m.method] = mj;
  }
  return j;
}

std::string format_report(const TrainReport& r) {
  std::ostringstream s;
  char line[256];
  std::snprintf(line, sizeof line, "training drapes %d, test drapes %d; trained in %.2f s\n", r.n_train, r.n_test, r.train_time);
  s << line;
  std::snprintf(line, sizeof line, "body PCA explains %.2f%% of the variance; garment PCA %.2f%% (", 100 * r.body_explained,
                100 * r.garment_explained);
  s << line;
  for (size_t k = 0; k < r.garment_explained_curve.size(); ++k)
    s << (k ? " " : "") << std::fixed << std::setprecision(1) << 100 * r.garment_explained_curve[k];
  s << " % with 1…" << r.garment_explained_curve.size() << " components)\n";
  s << "cross-validation (mean shape error, mm):";
  for (const auto& c : r.cv) {
    std::snprintf(line, sizeof line, " H=%d,λ=%g: %.2f;", c.hidden, c.decay, c.shape_mm);
    s << line;
  }
  std::snprintf(line, sizeof line, " ridge λ=%g: %.2f", r.ridge, r.ridge_cv_mm);
  s << line;
  if (r.hidden_silent)
    std::snprintf(line, sizeof line, "\nchosen: the ridge map (λ=%g), hidden layer silent: no network beat it in cross-validation\n", r.ridge);
  else
    std::snprintf(line, sizeof line, "\nchosen H=%d, weight decay %g; the average of %d such networks (%d epochs each on average); ridge λ=%g\n",
                  r.hidden, r.decay, r.ensemble, r.epochs, r.ridge);
  s << line;
  if (r.n_test > 0) {
    s << "test bodies       shape mm   position mm   (S / M / L shape mm)\n";
    for (const auto& m : r.methods) {
      std::snprintf(line, sizeof line, "  %-12s %9.2f %13.2f  ", m.method.c_str(), 1000 * m.mean_shape(), 1000 * m.mean_position());
      s << line;
      for (const auto& [c, e] : m.by_class()) {
        std::snprintf(line, sizeof line, " %s %.2f", c.c_str(), 1000 * e.first);
        s << line;
      }
      s << "\n";
    }
  }
  return s.str();
}

}  // namespace vfit::pipeline
