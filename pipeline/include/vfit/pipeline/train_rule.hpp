#pragma once
/// \file train_rule.hpp
/// Learning one garment size's deformation rule from its drape dataset, after the original
/// study: PCA of the training bodies (20 components) and of their drapes (10 components), and a
/// single-hidden-layer MLP from body coefficients to garment coefficients (each side centred and
/// scaled by one common factor, so that the training loss is the squared vertex error). The
/// hidden size H and the weight decay λ are chosen by k-fold cross-validation on the training bodies (error measured in mm on reconstructed garments; the PCA bases are fitted
/// once on all training bodies). With skip-layer connections the network starts as the
/// cross-validated ridge map with a silent hidden layer; when no (H, λ) beats that ridge map's
/// cross-validation error, the hidden layer stays silent (not trained: the rule is the ridge map,
/// TrainReport::hidden_silent), so that the chosen model is the best of both by cross-validation.
/// The final network is the average of TrainRuleOptions::ensemble networks of the chosen (H, λ)
/// from successive seeds (learn::average_networks: one single-hidden-layer network with their
/// hidden layers side by side), which lowers the variance that a single initialisation and
/// early-stopping split leaves (full reproduction, 72 training bodies: test shape error of the 8
/// rules 0.09–0.84 mm lower, each at or within 0.01 mm of ridge).
/// Baselines evaluated on the same test bodies:
///  - mean: the mean training drape, whatever the body;
///  - ridge: ridge regression body → garment coefficients (λ by the same cross-validation);
///  - nearest: the drape of the nearest training body (Euclidean in body PCA coefficients);
///  - pca_floor: the true drape projected onto the garment components, the best any rule with
///    these components can do.
#include "vfit/learn/rule.hpp"
#include "vfit/pipeline/drape_dataset.hpp"

#include <nlohmann/json.hpp>

#include <map>
#include <string>
#include <vector>

namespace vfit::pipeline {

/// The garment's rest shape for the rule (garment_rest.hpp): the dataset's pattern meshed again at
/// its resolution (found as recorded, else by name in pattern_dir()), which must give the
/// dataset's faces. Empty for a dataset that records no pattern. Throws InputError when the
/// pattern is missing or meshes to another garment.
GarmentRest dataset_garment_rest(const DrapeDataset& dataset);

struct TrainRuleOptions {
  int body_components = 20;
  int garment_components = 10;
  std::vector<int> hidden = {4, 8, 16, 32};
  std::vector<double> decay = {1e-3, 1e-2, 1e-1, 1};
  std::vector<double> ridge = {1e-3, 1e-2, 1e-1, 1, 10};
  int folds = 5;
  /// 0: every usable training drape; else at most this many, the first of each size class in
  /// turn (S, M, L, S, … in dataset order), so that a smaller training set stays balanced (the
  /// training-size curve of bench/table1.sh).
  int max_training = 0;
  learn::TrainOptions mlp;  ///< epochs, learning rate, early stopping; decay is overridden
  /// Networks averaged into the rule (learn::average_networks): the chosen (H, λ) trained from
  /// seeds mlp.seed … mlp.seed + ensemble − 1. Cross-validation chooses (H, λ) with single
  /// networks; the average only lowers the variance of the final one.
  int ensemble = 5;
  /// Skip-layer connections (mlp.hpp): the network's linear part is the cross-validated ridge
  /// regression, its hidden layer learns the rest. Off: the plain network of the original work.
  bool skip_layer = true;
};

/// Errors of one method on the test bodies (m).
struct MethodErrors {
  std::string method;
  std::vector<std::string> ids, classes;
  std::vector<double> shape, position;  ///< per test body
  double mean_shape() const;
  double mean_position() const;
  /// Means per size class ("S", "M", "L").
  std::map<std::string, std::pair<double, double>> by_class() const;
};

struct TrainReport {
  int n_train = 0, n_test = 0;
  double body_explained = 0, garment_explained = 0;  ///< share of variance of the kept components
  std::vector<double> garment_explained_curve;       ///< explained share with 1…k components
  int hidden = 0;
  double decay = 0, ridge = 0;
  double ridge_cv_mm = 0;      ///< the ridge map's cross-validation error (mean shape error, mm)
  /// No network beat the ridge map in cross-validation: the hidden layer was left silent
  /// (skip-layer networks only; the rule then predicts the ridge map).
  bool hidden_silent = false;
  struct CvRow { int hidden; double decay, shape_mm; };
  std::vector<CvRow> cv;
  int epochs = 0;        ///< training epochs of the final networks (mean over the ensemble)
  int ensemble = 0;      ///< networks averaged into the rule (0: hidden layer silent)
  double train_time = 0;  ///< s, the whole of train_rule (cross-validation included)
  std::vector<MethodErrors> methods;  ///< mlp, ridge, nearest, mean, pca_floor
};

struct TrainedRule {
  learn::Rule rule;
  TrainReport report;
};

/// Throws InputError when there are too few training drapes (fewer than 3) for the components.
TrainedRule train_rule(const DrapeDataset& data, const TrainRuleOptions& options = {});

nlohmann::json to_json(const TrainReport& r);
/// A human-readable report (explained variance, cross-validation, test errors per method).
std::string format_report(const TrainReport& r);

}  // namespace vfit::pipeline
