#include "vfit/refine/refiner.hpp"

#include "vfit/core/error.hpp"

#include <Eigen/CholmodSupport>

#include <chrono>
#include <optional>

namespace vfit::refine {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// A sparse SPD matrix (lower triangle stored) whose values change between solves but whose
/// pattern does not: analysed once, factorised per solve. Supernodal CHOLMOD for the fine
/// system, simplicial CHOLMOD (no BLAS calls, less overhead) for the small coarse one.
template <typename Llt>
struct FixedPatternSolver {
  Eigen::SparseMatrix<double> base;  ///< the constant part
  Eigen::SparseMatrix<double> M;     ///< base + the changing part, same pattern
  Llt llt;
  void set_base(Eigen::SparseMatrix<double> A) {
    base = std::move(A);
    base.makeCompressed();
    M = base;
    llt.analyzePattern(M);
  }
  /// Index of entry (r, c), r >= c, in the value array.
  int index(int r, int c) const {
    for (int k = base.outerIndexPtr()[c]; k < base.outerIndexPtr()[c + 1]; ++k)
      if (base.innerIndexPtr()[k] == r) return k;
    throw Error("refine: entry outside the analysed pattern");
  }
};

/// Lower triangle of a symmetric sparse matrix.
Eigen::SparseMatrix<double> lower(const Eigen::SparseMatrix<double>& A) { return A.triangularView<Eigen::Lower>(); }
}  // namespace

struct Refiner::Impl {
  RefineOptions opt;
  int nv = 0;
  Eigen::SparseMatrix<double> M0;  ///< w_s L + w_d I (full, symmetric): the displacement energy
  BodyProximity proximity;
  // Fine (direct) path: M = M0 + w_p D_A.
  FixedPatternSolver<Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower>> fine;
  std::vector<int> fine_diagonal;
  // Two-level path: K = Pᵀ M0 P + w_p Pᵀ D_A P.
  std::optional<Eigen::SparseMatrix<double>> P;
  Eigen::SparseMatrix<double, Eigen::RowMajor> P_rows;
  FixedPatternSolver<Eigen::CholmodSimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower>> coarse;
  /// For each fine vertex, the (value index, weight product) pairs its activation adds to K.
  std::vector<std::vector<std::pair<int, double>>> coarse_terms;

  Impl(const RowMatrixX3i& gf, const RowMatrixX3i& bf, const RefineOptions& o, const Eigen::SparseMatrix<double>* cs)
      : opt(o), proximity(bf) {
    nv = gf.size() ? gf.maxCoeff() + 1 : 0;
    const RowMatrixX2i E = unique_edges(gf);
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(E.rows() * 4 + nv);
    std::vector<double> deg(nv, 0.0);
    for (int e = 0; e < E.rows(); ++e) {
      const int a = E(e, 0), b = E(e, 1);
      t.emplace_back(a, b, -o.w_smoothness);
      t.emplace_back(b, a, -o.w_smoothness);
      deg[a] += o.w_smoothness;
      deg[b] += o.w_smoothness;
    }
    for (int i = 0; i < nv; ++i) t.emplace_back(i, i, deg[i] + o.w_damping);
    M0.resize(nv, nv);
    M0.setFromTriplets(t.begin(), t.end());
    if (!cs) {
      fine.set_base(lower(M0));
      fine_diagonal.resize(nv);
      for (int i = 0; i < nv; ++i) fine_diagonal[i] = fine.index(i, i);
      return;
    }
    if (cs->rows() != nv) throw InputError("refine: the coarse space has " + std::to_string(cs->rows()) + " rows, the garment " + std::to_string(nv) + " vertices");
    P = *cs;
    P_rows = *cs;
    // Pᵀ P has the pattern of Pᵀ D P for any D; adding it with weight 0 keeps every entry the
    // active set can touch in the analysed pattern.
    Eigen::SparseMatrix<double> K = Eigen::SparseMatrix<double>(P->transpose()) * M0 * (*P);
    Eigen::SparseMatrix<double> PtP = Eigen::SparseMatrix<double>(P->transpose()) * (*P);
    K += 0.0 * PtP;
    coarse.set_base(lower(K));
    coarse_terms.resize(nv);
    for (int i = 0; i < nv; ++i) {
      std::vector<std::pair<int, double>> w;
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(P_rows, i); it; ++it) w.emplace_back(static_cast<int>(it.col()), it.value());
      for (const auto& [a, wa] : w)
        for (const auto& [b, wb] : w)
          if (a >= b) coarse_terms[i].emplace_back(coarse.index(a, b), wa * wb);
    }
  }
};

Refiner::Refiner(const RowMatrixX3i& gf, const RowMatrixX3i& bf, const RefineOptions& o, const Eigen::SparseMatrix<double>* cs)
    : m(std::make_unique<Impl>(gf, bf, o, cs)) {}
Refiner::~Refiner() = default;
Refiner::Refiner(Refiner&&) noexcept = default;
Refiner& Refiner::operator=(Refiner&&) noexcept = default;
const RefineOptions& Refiner::options() const { return m->opt; }

RefineResult Refiner::refine(const RowMatrixX3d& body, const RowMatrixX3d& Yhat) {
  const auto t0 = Clock::now();
  if (Yhat.rows() != m->nv)
    throw InputError("refine: the garment has " + std::to_string(Yhat.rows()) + " vertices, the refiner's topology " +
                     std::to_string(m->nv));
  if (!Yhat.allFinite()) throw InputError("refine: non-finite garment positions");
  if (!body.allFinite()) throw InputError("refine: non-finite body positions");
  const RefineOptions& o = m->opt;
  const double reach = o.clearance;
  RefineResult r;
  r.garment = Yhat;
  auto tq = Clock::now();
  m->proximity.set_body(body);
  Proximity px = m->proximity.query(Yhat, reach);
  r.time_proximity += since(tq);
  // Re-queries after a solve only visit vertices that may now be within reach: those that were
  // inside or close, and those that moved by more than their margin (a lower bound of their
  // distance beyond reach) since their last query.
  Eigen::VectorXd margin(m->nv);  // how far beyond reach each vertex was at its last query (lower bound)
  auto margin_of = [&](int i) { return px.distance[i] < reach ? -1.0 : px.bound[i] - reach; };  // inside or close: always re-query
  for (int i = 0; i < m->nv; ++i) margin[i] = margin_of(i);
  RowMatrixX3d last = Yhat;
  for (int i = 0; i < m->nv; ++i) {
    r.inside_before += px.distance[i] < 0;
    r.close_before += px.distance[i] < o.clearance;
  }
  if (r.close_before == 0) {
    r.time = since(t0);
    return r;
  }
  std::vector<char> active(m->nv, 0);
  RowMatrixX3d T = Yhat;  // targets of the active vertices
  for (int it = 0; it < o.iterations; ++it) {
    bool changed = false;
    for (int i = 0; i < m->nv; ++i) {
      if (px.distance[i] < o.clearance) {
        T.row(i) = px.point.row(i) + o.clearance * px.normal.row(i);
        changed |= !active[i];
        active[i] = 1;
      } else if (active[i]) {
        T.row(i) = r.garment.row(i);
      }
    }
    if (!changed && it > 0) break;
    const auto tf = Clock::now();
    auto load = [&](auto& S, auto&& add) {
      std::copy(S.base.valuePtr(), S.base.valuePtr() + S.base.nonZeros(), S.M.valuePtr());
      for (int i = 0; i < m->nv; ++i)
        if (active[i]) add(S.M.valuePtr(), i);
      S.llt.factorize(S.M);
      if (S.llt.info() != Eigen::Success) throw Error("refine: the system is not positive definite");
    };
    if (m->P)
      load(m->coarse, [&](double* v, int i) {
        for (const auto& [k, w] : m->coarse_terms[i]) v[k] += o.w_penetration * w;
      });
    else
      load(m->fine, [&](double* v, int i) { v[m->fine_diagonal[i]] += o.w_penetration; });
    r.time_factor += since(tf);
    const auto ts = Clock::now();
    if (m->P) {
      // Coarse displacement z: (Pᵀ M0 P + w_p Pᵀ D P) z = w_p Pᵀ D (T − Ŷ).
      RowMatrixX3d f = RowMatrixX3d::Zero(m->nv, 3);
      for (int i = 0; i < m->nv; ++i)
        if (active[i]) f.row(i) = o.w_penetration * (T.row(i) - Yhat.row(i));
      const RowMatrixX3d rhs = m->P->transpose() * f;
      const RowMatrixX3d z = m->coarse.llt.solve(rhs);
      r.garment = Yhat + (*m->P) * z;
    } else {
      RowMatrixX3d rhs = m->M0 * Yhat;
      for (int i = 0; i < m->nv; ++i)
        if (active[i]) rhs.row(i) += o.w_penetration * T.row(i);
      r.garment = m->fine.llt.solve(rhs);
    }
    r.time_solve += since(ts);
    ++r.solves;
    tq = Clock::now();
    std::vector<int> rows;
    for (int i = 0; i < m->nv; ++i)
      if (margin[i] < 0 || (r.garment.row(i) - last.row(i)).norm() >= margin[i]) rows.push_back(i);
    m->proximity.update(r.garment, reach, rows, px);
    for (int i : rows) margin[i] = margin_of(i);
    for (int i : rows) last.row(i) = r.garment.row(i);
    r.time_proximity += since(tq);
  }
  if (m->P) {
    // The fine residual: every vertex still closer than ε goes out to ε along the body normal;
    // moved vertices are queried again (a vertex deep inside may need a second push once its
    // nearest body point is found from outside, and in a fold such as the armpit a push out of one
    // surface can land in the other), at most ten rounds.
    for (int round = 0; round < 10; ++round) {
      std::vector<int> moved;
      for (int i = 0; i < m->nv; ++i)
        if (px.distance[i] < o.clearance) {
          r.garment.row(i) += (o.clearance - px.distance[i]) * px.normal.row(i);
          moved.push_back(i);
        }
      r.projected += static_cast<int>(moved.size());
      if (moved.empty()) break;
      tq = Clock::now();
      m->proximity.update(r.garment, reach, moved, px);
      r.time_proximity += since(tq);
      // Within rounding, a vertex just pushed out to ε reads as at ε: not moved again.
      for (int i : moved)
        if (px.distance[i] > o.clearance - 1e-9) px.distance[i] = std::max(px.distance[i], o.clearance);
    }
  }
  for (int i = 0; i < m->nv; ++i) {
    r.inside_after += px.distance[i] < 0;
    r.active += active[i];
  }
  r.time = since(t0);
  return r;
}

}  // namespace vfit::refine
