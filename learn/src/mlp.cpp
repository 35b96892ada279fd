#include "vfit/learn/mlp.hpp"

#include "vfit/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace vfit::learn {

Eigen::VectorXd Mlp::operator()(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  Eigen::VectorXd y = W2 * (W1 * x + b1).array().tanh().matrix() + b2;
  if (W0.size()) y += W0 * x;
  return y;
}

Eigen::MatrixXd Mlp::evaluate(const Eigen::Ref<const Eigen::MatrixXd>& X) const {
  const Eigen::MatrixXd A = ((X * W1.transpose()).rowwise() + b1.transpose()).array().tanh();
  Eigen::MatrixXd Y = (A * W2.transpose()).rowwise() + b2.transpose();
  if (W0.size()) Y += X * W0.transpose();
  return Y;
}

Eigen::VectorXd Mlp::parameters() const {
  Eigen::VectorXd t(W1.size() + b1.size() + W2.size() + b2.size());
  t << Eigen::Map<const Eigen::VectorXd>(W1.data(), W1.size()), b1, Eigen::Map<const Eigen::VectorXd>(W2.data(), W2.size()), b2;
  return t;
}

void Mlp::set_parameters(const Eigen::Ref<const Eigen::VectorXd>& t) {
  Eigen::Index o = 0;
  W1 = Eigen::Map<const Eigen::MatrixXd>(t.data() + o, W1.rows(), W1.cols());
  o += W1.size();
  b1 = t.segment(o, b1.size());
  o += b1.size();
  W2 = Eigen::Map<const Eigen::MatrixXd>(t.data() + o, W2.rows(), W2.cols());
  o += W2.size();
  b2 = t.segment(o, b2.size());
}

Mlp average_networks(const std::vector<Mlp>& nets) {
  if (nets.empty()) throw InputError("average_networks: no networks");
  const Mlp& first = nets.front();
  int hidden = 0;
  for (const Mlp& n : nets) {
    if (n.inputs() != first.inputs() || n.outputs() != first.outputs())
      throw InputError("average_networks: the networks map " + std::to_string(n.inputs()) + " → " + std::to_string(n.outputs()) +
                       " and " + std::to_string(first.inputs()) + " → " + std::to_string(first.outputs()));
    if (n.W0.rows() != first.W0.rows() || n.W0.cols() != first.W0.cols() || (n.W0.size() && n.W0 != first.W0))
      throw InputError("average_networks: the networks have different skip-layer weights");
    hidden += n.hidden();
  }
  const double m = static_cast<double>(nets.size());
  Mlp a;
  a.W1.resize(hidden, first.inputs());
  a.b1.resize(hidden);
  a.W2.resize(first.outputs(), hidden);
  a.b2 = Eigen::VectorXd::Zero(first.outputs());
  a.W0 = first.W0;
  int row = 0;
  for (const Mlp& n : nets) {
    a.W1.middleRows(row, n.hidden()) = n.W1;
    a.b1.segment(row, n.hidden()) = n.b1;
    a.W2.middleCols(row, n.hidden()) = n.W2 / m;
    a.b2 += n.b2 / m;
    row += n.hidden();
  }
  return a;
}

Mlp make_mlp(int in, int hidden, int out, std::uint64_t seed) {
  if (in < 1 || hidden < 1 || out < 1) throw InputError("MLP dimensions must be positive");
  std::mt19937_64 rng(seed);
  auto glorot = [&](int rows, int cols) {
    const double a = std::sqrt(6.0 / (rows + cols));
    std::uniform_real_distribution<double> u(-a, a);
    Eigen::MatrixXd M(rows, cols);
    for (Eigen::Index j = 0; j < M.cols(); ++j)
      for (Eigen::Index i = 0; i < M.rows(); ++i) M(i, j) = u(rng);
    return M;
  };
  Mlp m;
  m.W1 = glorot(hidden, in);
  m.b1 = Eigen::VectorXd::Zero(hidden);
  m.W2 = glorot(out, hidden);
  m.b2 = Eigen::VectorXd::Zero(out);
  return m;
}

double mlp_loss(const Mlp& net, const Eigen::Ref<const Eigen::MatrixXd>& X, const Eigen::Ref<const Eigen::MatrixXd>& Y,
                double decay, Eigen::VectorXd* grad) {
  const double n = static_cast<double>(X.rows());
  const Eigen::MatrixXd Z = (X * net.W1.transpose()).rowwise() + net.b1.transpose();  // N × H
  const Eigen::MatrixXd A = Z.array().tanh();
  Eigen::MatrixXd R = ((A * net.W2.transpose()).rowwise() + net.b2.transpose()) - Y;  // N × out
  if (net.W0.size()) R += X * net.W0.transpose();
  const double loss = 0.5 * R.squaredNorm() / n + 0.5 * decay * (net.W1.squaredNorm() + net.W2.squaredNorm());
  if (grad) {
    // Backpropagation: dL/dW2 = Rᵀ A / n, dL/db2 = Σ R / n, δ = (R W2) ⊙ (1 − A²),
    // dL/dW1 = δᵀ X / n, dL/db1 = Σ δ / n, plus the decay terms.
    const Eigen::MatrixXd gW2 = R.transpose() * A / n + decay * net.W2;
    const Eigen::VectorXd gb2 = R.colwise().sum().transpose() / n;
    const Eigen::MatrixXd delta = ((R * net.W2).array() * (1.0 - A.array().square())).matrix();
    const Eigen::MatrixXd gW1 = delta.transpose() * X / n + decay * net.W1;
    const Eigen::VectorXd gb1 = delta.colwise().sum().transpose() / n;
    grad->resize(net.W1.size() + net.b1.size() + net.W2.size() + net.b2.size());
    *grad << Eigen::Map<const Eigen::VectorXd>(gW1.data(), gW1.size()), gb1, Eigen::Map<const Eigen::VectorXd>(gW2.data(), gW2.size()), gb2;
  }
  return loss;
}

TrainReport train_mlp(Mlp& net, const Eigen::Ref<const Eigen::MatrixXd>& X, const Eigen::Ref<const Eigen::MatrixXd>& Y,
                      const TrainOptions& opt) {
  if (X.rows() != Y.rows() || X.cols() != net.inputs() || Y.cols() != net.outputs())
    throw InputError("MLP training: data shapes do not match the network");
  const Eigen::Index n = X.rows();
  std::vector<Eigen::Index> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(opt.seed);
  std::shuffle(order.begin(), order.end(), rng);
  const Eigen::Index nv = opt.validation_share > 0 && n >= 5 ? std::max<Eigen::Index>(1, std::lround(opt.validation_share * n)) : 0;
  Eigen::MatrixXd Xt(n - nv, X.cols()), Yt(n - nv, Y.cols()), Xv(nv, X.cols()), Yv(nv, Y.cols());
  for (Eigen::Index i = 0; i < n; ++i) {
    if (i < nv) {
      Xv.row(i) = X.row(order[i]);
      Yv.row(i) = Y.row(order[i]);
    } else {
      Xt.row(i - nv) = X.row(order[i]);
      Yt.row(i - nv) = Y.row(order[i]);
    }
  }
  Eigen::VectorXd theta = net.parameters(), m = Eigen::VectorXd::Zero(theta.size()), v = m, g;
  Eigen::VectorXd best = theta;
  double best_val = std::numeric_limits<double>::infinity();
  int since_best = 0;
  TrainReport rep;
  const double b1 = 0.9, b2 = 0.999, eps = 1e-8;
  for (int epoch = 1; epoch <= opt.max_epochs; ++epoch) {
    net.set_parameters(theta);
    rep.train_loss = mlp_loss(net, Xt, Yt, opt.decay, &g);
    m = b1 * m + (1 - b1) * g;
    v = b2 * v + (1 - b2) * g.cwiseProduct(g);
    const double c1 = 1 - std::pow(b1, epoch), c2 = 1 - std::pow(b2, epoch);
    theta -= opt.learning_rate * ((m / c1).array() / ((v / c2).array().sqrt() + eps)).matrix();
    rep.epochs = epoch;
    if (nv > 0) {
      net.set_parameters(theta);
      const double val = mlp_loss(net, Xv, Yv, 0.0);
      if (val < best_val) {
        best_val = val;
        best = theta;
        since_best = 0;
      } else if (++since_best >= opt.patience) {
        break;
      }
    } else {
      best = theta;
    }
  }
  net.set_parameters(best);
  rep.validation_loss = nv > 0 ? best_val : 0.0;
  rep.train_loss = mlp_loss(net, Xt, Yt, opt.decay);
  return rep;
}

}  // namespace vfit::learn
