#pragma once
/// \file mlp.hpp
/// A single-hidden-layer, fully connected feed-forward network, y = W2·tanh(W1·x + b1) + b2,
/// optionally with skip-layer connections W0·x from the inputs straight to the outputs (Ripley
/// 1996, "Pattern Recognition and Neural Networks", §5.2; R's nnet `skip = TRUE`), trained by
/// backpropagation on a mean-squared error with weight decay (L2 on W1 and W2). The skip
/// weights are held fixed while training (set them first, e.g. to a ridge regression: the hidden
/// layer then learns what the linear map misses, and with W2 starting at zero the network starts
/// as that linear map).
/// The optimiser is full-batch Adam (Kingma & Ba 2015) with early stopping on a held-out share
/// of the training set; initialisation is seeded (Glorot), so training is deterministic.
#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace vfit::learn {

struct Mlp {
  Eigen::MatrixXd W1;  ///< H × in
  Eigen::VectorXd b1;  ///< H
  Eigen::MatrixXd W2;  ///< out × H
  Eigen::VectorXd b2;  ///< out
  Eigen::MatrixXd W0;  ///< out × in skip-layer weights, or empty (none); not trained by train_mlp

  int inputs() const { return static_cast<int>(W1.cols()); }
  int hidden() const { return static_cast<int>(W1.rows()); }
  int outputs() const { return static_cast<int>(W2.rows()); }
  Eigen::VectorXd operator()(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  /// Row-wise evaluation of N inputs (N × in) → N × out.
  Eigen::MatrixXd evaluate(const Eigen::Ref<const Eigen::MatrixXd>& X) const;
  /// The trained parameters as one vector (W1, b1, W2, b2, column-major; not W0) and back.
  Eigen::VectorXd parameters() const;
  void set_parameters(const Eigen::Ref<const Eigen::VectorXd>& theta);
};

/// The average of networks with the same inputs, outputs and skip-layer weights (an ensemble, e.g.
/// trained from different initialisations: Hansen & Salamon 1990, "Neural network ensembles";
/// Krogh & Vedelsby 1995 show the average's error is the members' mean error less their spread)
/// as one single-hidden-layer network: the members' hidden layers side by side (H₁ + … + H_M
/// units), their output weights and biases divided by M. Its output is exactly the mean of the
/// members' outputs. Throws InputError for an empty list or members that differ in shape or in W0.
Mlp average_networks(const std::vector<Mlp>& nets);

/// Creates a network with Glorot-uniform weights from `seed` and zero biases.
Mlp make_mlp(int inputs, int hidden, int outputs, std::uint64_t seed);

/// Loss = mean over samples of ½‖f(x) − y‖² + ½·decay·(‖W1‖² + ‖W2‖²), and its gradient with
/// respect to `parameters()` by backpropagation.
double mlp_loss(const Mlp& net, const Eigen::Ref<const Eigen::MatrixXd>& X, const Eigen::Ref<const Eigen::MatrixXd>& Y,
                double decay, Eigen::VectorXd* gradient = nullptr);

struct TrainOptions {
  int max_epochs = 4000;
  double learning_rate = 3e-3;
  double decay = 1e-3;
  double validation_share = 0.15;  ///< held-out share for early stopping (0: none)
  int patience = 300;              ///< epochs without validation improvement before stopping
  std::uint64_t seed = 1;
};

struct TrainReport {
  int epochs = 0;
  double train_loss = 0, validation_loss = 0;
};

/// Trains `net` in place on rows of X (N × in) → Y (N × out); keeps the best-validation weights.
TrainReport train_mlp(Mlp& net, const Eigen::Ref<const Eigen::MatrixXd>& X, const Eigen::Ref<const Eigen::MatrixXd>& Y,
                      const TrainOptions& options = {});

}  // namespace vfit::learn
