#include "vfit/sim/projective_sim.hpp"

#include "vfit/core/timer.hpp"

#include "vfit/core/error.hpp"

#include "vfit/linalg/spd_solver.hpp"
#include <Eigen/Sparse>

#include <chrono>
#include <cmath>

namespace vfit::sim {

namespace {
using Clock = std::chrono::steady_clock;
using SpMat = Eigen::SparseMatrix<double>;
}  // namespace

struct ProjectiveClothSimulator::Impl {
  SpMat constant;   // M/h² + springs + bending (+ pins)
  SpMat stitches;   // unit-scale stitch Laplacian
  SpMat A;
  SpMat J;          // n × #springs: column s = k_s (e_i − e_j)
  linalg::SpdSolver llt{linalg::SolverKind::Cholmod};  ///< the system matrix, refactorised when the stitch scale changes
  bool analyzed = false;
  std::vector<double> safe;  // lower bound of each vertex's distance to the obstacles
  double pin_weight = 0;
};

ProjectiveClothSimulator::ProjectiveClothSimulator(ClothModel model, const RowMatrixX3d& x0,
                                                   std::vector<const Collider*> colliders, const ProjectiveOptions& opt)
    : m_model(std::move(model)), m_x(x0), m_v(RowMatrixX3d::Zero(x0.rows(), 3)), m_colliders(std::move(colliders)),
      m_opt(opt), m_pinned(x0.rows(), false), m_pin_target(x0), m_impl(std::make_unique<Impl>()) {
  if (x0.rows() != m_model.num_vertices) throw Error("projective simulator: positions do not match the model");
  check_finite(x0, "projective simulator initial positions");
  m_impl->safe.assign(x0.rows(), -1.0);
  refactor();
}

ProjectiveClothSimulator::~ProjectiveClothSimulator() = default;

void ProjectiveClothSimulator::pin(int v) {
  m_pinned.at(v) = true;
  m_pin_target.row(v) = m_x.row(v);
  m_v.row(v).setZero();
  m_factored_scale = -1;  // the pin weights enter the matrix
  refactor();
}

void ProjectiveClothSimulator::set_stitch_scale(double s) {
  // Quantised to powers of two, so that a smoothly growing stiffness refactorises rarely.
  const double q = std::exp2(std::round(std::log2(std::max(s, 1e-12))));
  if (q != m_stitch_scale) {
    m_stitch_scale = q;
    refactor();
  }
}

void ProjectiveClothSimulator::refactor() {
  const auto t0 = Clock::now();
  auto& I = *m_impl;
  const int n = m_model.num_vertices;
  const double h = m_opt.dt;
  if (m_factored_scale < 0) {
    std::vector<Eigen::Triplet<double>> t, ts, tj;
    double mmax = m_model.mass.maxCoeff();
    I.pin_weight = 1e4 * mmax / (h * h);
    for (int i = 0; i < n; ++i) t.emplace_back(i, i, m_model.mass(i) / (h * h) + (m_pinned[i] ? I.pin_weight : 0.0));
    for (size_t e = 0; e < m_model.springs.size(); ++e) {
      const auto& s = m_model.springs[e];
      t.emplace_back(s.i, s.i, s.k);
      t.emplace_back(s.j, s.j, s.k);
      t.emplace_back(std::max(s.i, s.j), std::min(s.i, s.j), -s.k);
      tj.emplace_back(s.i, static_cast<int>(e), s.k);
      tj.emplace_back(s.j, static_cast<int>(e), -s.k);
    }
    for (const auto& b : m_model.bends)
      for (int a = 0; a < 4; ++a)
        for (int c = 0; c < 4; ++c)
          if (b.v[a] >= b.v[c]) t.emplace_back(b.v[a], b.v[c], b.K(a) * b.K(c));
    for (const auto& s : m_model.stitches) {
      if (s.i == s.j) continue;
      ts.emplace_back(s.i, s.i, s.k);
      ts.emplace_back(s.j, s.j, s.k);
      ts.emplace_back(std::max(s.i, s.j), std::min(s.i, s.j), -s.k);
    }
    I.constant.resize(n, n);
    I.constant.setFromTriplets(t.begin(), t.end());
    I.stitches.resize(n, n);
    I.stitches.setFromTriplets(ts.begin(), ts.end());
    I.J.resize(n, static_cast<int>(m_model.springs.size()));
    I.J.setFromTriplets(tj.begin(), tj.end());
  }
  I.A = I.constant + m_stitch_scale * I.stitches;
  if (!I.analyzed) {
    I.llt.analyze(I.A);
    I.analyzed = true;
  }
  if (!I.llt.factorize(I.A)) throw Error("projective simulator: the system matrix is not positive definite");
  m_factored_scale = m_stitch_scale;
  ++m_factorizations;
  m_timers.factorization += seconds_since(t0);
}

double ProjectiveClothSimulator::step() {
  auto& I = *m_impl;
  const int n = m_model.num_vertices;
  const double h = m_opt.dt;
  const auto t_col = Clock::now();
  // Contacts at the start of the step: the nearest obstacle plane of every vertex within reach.
  struct Plane {
    int i;
    Eigen::Vector3d n, c;
    double floor;  // the least distance allowed this step (deep penetrations leave gradually)
  };
  std::vector<Plane> planes;
  const double reach = m_opt.thickness;
  for (int i = 0; i < n; ++i) {
    if (m_pinned[i]) continue;
    // Motion in the step is not known before the solve: allow for the current speed and at
    // least `contact_reach` more.
    const double travel = m_v.row(i).norm() * h + m_opt.contact_reach;
    if (I.safe[i] > reach + travel) continue;
    Contact best;
    const bool found = nearest_contact(m_colliders, m_x.row(i).transpose(), 1.0, best);
    I.safe[i] = found ? best.distance : 1.0;
    if (found && best.distance < m_opt.thickness + travel)
      planes.push_back({i, best.normal, best.point, std::min(m_opt.thickness, best.distance + m_opt.max_push_speed * h)});
  }
  m_timers.collision += seconds_since(t_col);

  const auto t_asm = Clock::now();
  const RowMatrixX3d x0 = m_x;
  RowMatrixX3d y = x0 + (h / (1 + h * m_opt.damping)) * m_v;
  y.rowwise() += (h * h * m_gravity_scale * m_opt.gravity).transpose();
  Eigen::MatrixXd inertia(n, 3);
  for (int i = 0; i < n; ++i) {
    inertia.row(i) = m_model.mass(i) / (h * h) * y.row(i);
    if (m_pinned[i]) inertia.row(i) += I.pin_weight * m_pin_target.row(i);
  }
  RowMatrixX3d x = y;
  for (int i = 0; i < n; ++i)
    if (m_pinned[i]) x.row(i) = m_pin_target.row(i);
  const int ns = static_cast<int>(m_model.springs.size());
  Eigen::MatrixXd D(ns, 3);
  m_timers.assembly += seconds_since(t_asm);
  for (int it = 0; it < m_opt.iterations; ++it) {
    const auto t_local = Clock::now();
    for (int s = 0; s < ns; ++s) {
      const auto& sp = m_model.springs[s];
      const Eigen::RowVector3d d = x.row(sp.i) - x.row(sp.j);
      const double l = d.norm();
      D.row(s) = l > 0 ? Eigen::RowVector3d(sp.rest / l * d) : Eigen::RowVector3d::Zero();
    }
    const Eigen::MatrixXd rhs = inertia + I.J * D;
    m_timers.assembly += seconds_since(t_local);
    const auto t_sol = Clock::now();
    x = I.llt.solve(rhs);
    m_timers.solve += seconds_since(t_sol);
    const auto t_c = Clock::now();
    for (const auto& p : planes) {
      const Eigen::Vector3d r = x.row(p.i).transpose() - p.c;
      const double d = p.n.dot(r);
      // A contact plane only stands for the obstacle near its contact point.
      if (d < p.floor && (r - d * p.n).squaredNorm() < m_opt.plane_radius * m_opt.plane_radius) {
        x.row(p.i) += (p.floor - d) * p.n.transpose();
        // Position-based Coulomb friction (Macklin et al. 2014): the tangential displacement of
        // the step shrinks by at most μ × the normal correction (the weight's share included).
        const double dn = (p.floor - d) + m_gravity_scale * std::max(0.0, -m_opt.gravity.dot(p.n)) * h * h;
        Eigen::Vector3d dx = x.row(p.i).transpose() - x0.row(p.i).transpose();
        const Eigen::Vector3d dxt = dx - dx.dot(p.n) * p.n;
        const double t = dxt.norm();
        if (t > 0) x.row(p.i) -= (dxt * std::min(1.0, m_opt.friction * dn / t)).transpose();
      }
    }
    m_timers.collision += seconds_since(t_c);
  }
  if (!x.allFinite()) throw Error("projective simulator: non-finite positions");
  const auto t_post = Clock::now();
  m_v = (x - x0) / h;
  // No vertex leaves the step moving into its contact plane.
  for (const auto& p : planes) {
    const double vn = m_v.row(p.i).dot(p.n);
    if (vn < 0 && p.n.dot(x.row(p.i).transpose() - p.c) < 1.5 * m_opt.thickness) m_v.row(p.i) -= vn * p.n.transpose();
  }
  for (int i = 0; i < n; ++i) {
    if (m_pinned[i]) {
      x.row(i) = m_pin_target.row(i);
      m_v.row(i).setZero();
    }
    I.safe[i] -= (x.row(i) - x0.row(i)).norm();
  }
  m_x = x;
  m_timers.collision += seconds_since(t_post);
  m_time += h;
  ++m_steps;
  return h;
}


}  // namespace vfit::sim
