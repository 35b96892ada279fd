#include "vfit/refine/refiner.hpp"

#include "vfit/core/error.hpp"

#include <Eigen/CholmodSupport>

#include <chrono>

namespace vfit::refine {

struct Refiner::Impl {
  RefineOptions opt;
  int nv = 0;
  Eigen::SparseMatrix<double> M0;     ///< w_s L + w_d I
  std::vector<double*> diagonal;      ///< pointers to the diagonal entries of M (a copy of M0)
  Eigen::SparseMatrix<double> M;
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> solver;
  BodyProximity proximity;
  Impl(const RowMatrixX3i& gf, const RowMatrixX3i& bf, const RefineOptions& o) : opt(o), proximity(bf) {
    nv = gf.size() ? gf.maxCoeff() + 1 : 0;
    const RowMatrixX2i E = unique_edges(gf);
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(E.rows() * 3 + nv);
    std::vector<double> deg(nv, 0.0);
    for (int e = 0; e < E.rows(); ++e) {
      const int a = std::max(E(e, 0), E(e, 1)), b = std::min(E(e, 0), E(e, 1));
      t.emplace_back(a, b, -o.w_smoothness);  // lower triangle
      deg[a] += o.w_smoothness;
      deg[b] += o.w_smoothness;
    }
    for (int i = 0; i < nv; ++i) t.emplace_back(i, i, deg[i] + o.w_damping);
    M0.resize(nv, nv);
    M0.setFromTriplets(t.begin(), t.end());
    M0.makeCompressed();
    M = M0;
    diagonal.resize(nv);
    for (int c = 0; c < nv; ++c)
      for (Eigen::SparseMatrix<double>::InnerIterator it(M, c); it; ++it)
        if (it.row() == c) diagonal[c] = &it.valueRef();
    solver.analyzePattern(M);
  }
  /// The full symmetric product (w_s L + w_d I)·X from the stored lower triangle.
  RowMatrixX3d apply_M0(const RowMatrixX3d& X) const {
    return M0.selfadjointView<Eigen::Lower>() * X;
  }
};

Refiner::Refiner(const RowMatrixX3i& gf, const RowMatrixX3i& bf, const RefineOptions& o)
    : m(std::make_unique<Impl>(gf, bf, o)) {}
Refiner::~Refiner() = default;
Refiner::Refiner(Refiner&&) noexcept = default;
Refiner& Refiner::operator=(Refiner&&) noexcept = default;
const RefineOptions& Refiner::options() const { return m->opt; }

RefineResult Refiner::refine(const RowMatrixX3d& body, const RowMatrixX3d& Yhat) {
  const auto t0 = std::chrono::steady_clock::now();
  if (Yhat.rows() != m->nv)
    throw InputError("refine: the garment has " + std::to_string(Yhat.rows()) + " vertices, the refiner's topology " +
                     std::to_string(m->nv));
  if (!Yhat.allFinite()) throw InputError("refine: non-finite garment positions");
  if (!body.allFinite()) throw InputError("refine: non-finite body positions");
  const RefineOptions& o = m->opt;
  RefineResult r;
  r.garment = Yhat;
  Proximity px = m->proximity.query(body, Yhat, o.cull);
  for (int i = 0; i < m->nv; ++i) {
    r.inside_before += px.distance[i] < 0;
    r.close_before += px.distance[i] < o.clearance;
  }
  if (r.close_before == 0) {
    r.time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  }
  std::vector<char> active(m->nv, 0);
  RowMatrixX3d T = Yhat;  // targets of the active vertices
  const RowMatrixX3d base = m->apply_M0(Yhat);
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
    for (int i = 0; i < m->nv; ++i) *m->diagonal[i] = m->M0.coeff(i, i) + (active[i] ? o.w_penetration : 0.0);
    m->solver.factorize(m->M);
    if (m->solver.info() != Eigen::Success) throw Error("refine: the system is not positive definite");
    RowMatrixX3d rhs = base;
    for (int i = 0; i < m->nv; ++i)
      if (active[i]) rhs.row(i) += o.w_penetration * T.row(i);
    r.garment = m->solver.solve(rhs);
    ++r.solves;
    px = m->proximity.query(body, r.garment, o.cull);
  }
  for (int i = 0; i < m->nv; ++i) {
    r.inside_after += px.distance[i] < 0;
    r.active += active[i];
  }
  r.time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace vfit::refine
