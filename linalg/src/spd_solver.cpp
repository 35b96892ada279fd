#include "vfit/linalg/spd_solver.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/IterativeLinearSolvers>

namespace vfit::linalg {

namespace {
using Llt = Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower>;

/// An Eigen preconditioner that applies a (possibly outdated) Cholesky factorisation.
class FactorPreconditioner {
public:
  using StorageIndex = int;
  enum { ColsAtCompileTime = Eigen::Dynamic, MaxColsAtCompileTime = Eigen::Dynamic };
  FactorPreconditioner() = default;
  template <typename M>
  FactorPreconditioner& analyzePattern(const M&) { return *this; }
  template <typename M>
  FactorPreconditioner& factorize(const M&) { return *this; }
  template <typename M>
  FactorPreconditioner& compute(const M&) { return *this; }
  template <typename Rhs>
  Rhs solve(const Rhs& b) const { return llt ? Rhs(llt->solve(b)) : b; }
  Eigen::ComputationInfo info() const { return Eigen::Success; }
  const Llt* llt = nullptr;
};
}  // namespace

struct SpdSolver::Impl {
  SolverKind kind;
  double tolerance;
  Llt llt;
  Eigen::CholmodSimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower> simplicial;
  bool ok = false;
  mutable Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::DiagonalPreconditioner<double>> cg;
  mutable Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower, FactorPreconditioner> lagged;
  const Eigen::SparseMatrix<double>* A = nullptr;
  bool analyzed = false, stale = true;
  mutable int iterations = 0;
  int factorizations = 0;
};

SpdSolver::SpdSolver(SolverKind kind, double tol) : m_impl(std::make_unique<Impl>()) {
  m_impl->kind = kind;
  m_impl->tolerance = tol;
  // A failed factorisation (not positive definite) is reported by factorize()'s return value and
  // handled by the caller (a smaller step); CHOLMOD's own warning on stderr would only clutter the
  // progress bar of a long run.
  m_impl->llt.cholmod().print = 0;
  m_impl->simplicial.cholmod().print = 0;
}
SpdSolver::~SpdSolver() = default;
SpdSolver::SpdSolver(SpdSolver&&) noexcept = default;
SpdSolver& SpdSolver::operator=(SpdSolver&&) noexcept = default;

void SpdSolver::analyze(const Eigen::SparseMatrix<double>& A) {
  if (m_impl->kind == SolverKind::Pcg)
    m_impl->cg.analyzePattern(A);
  else if (m_impl->kind == SolverKind::CholmodSimplicial)
    m_impl->simplicial.analyzePattern(A);
  else
    m_impl->llt.analyzePattern(A);
  m_impl->analyzed = true;
}

bool SpdSolver::factorize(const Eigen::SparseMatrix<double>& A) {
  if (!m_impl->analyzed) analyze(A);
  auto& I = *m_impl;
  I.ok = factorize_now(I, A);
  return I.ok;
}

bool SpdSolver::factorize_now(Impl& I, const Eigen::SparseMatrix<double>& A) {
  switch (I.kind) {
    case SolverKind::Cholmod:
      I.llt.factorize(A);
      ++I.factorizations;
      return I.llt.info() == Eigen::Success;
    case SolverKind::CholmodSimplicial:
      I.simplicial.factorize(A);
      ++I.factorizations;
      return I.simplicial.info() == Eigen::Success;
    case SolverKind::Pcg:
      I.cg.setTolerance(I.tolerance);
      I.cg.setMaxIterations(2000);
      I.cg.factorize(A);  // the Jacobi preconditioner; keeps a reference to A
      return I.cg.info() == Eigen::Success;
    case SolverKind::LaggedCholmod:
      I.A = &A;
      if (I.stale) {
        I.llt.factorize(A);
        ++I.factorizations;
        I.stale = false;
        if (I.llt.info() != Eigen::Success) return false;
      }
      I.lagged.setTolerance(I.tolerance);
      I.lagged.setMaxIterations(60);
      I.lagged.compute(A);
      I.lagged.preconditioner().llt = &I.llt;
      return true;
  }
  return false;
}

Eigen::VectorXd SpdSolver::solve(const Eigen::VectorXd& b, const Eigen::VectorXd& guess) const {
  auto& I = *m_impl;
  const bool warm = guess.size() == b.size();
  switch (I.kind) {
    case SolverKind::Cholmod:
      I.iterations = 0;
      return I.llt.solve(b);
    case SolverKind::CholmodSimplicial:
      I.iterations = 0;
      return I.simplicial.solve(b);
    case SolverKind::Pcg: {
      Eigen::VectorXd x = warm ? Eigen::VectorXd(I.cg.solveWithGuess(b, guess)) : Eigen::VectorXd(I.cg.solve(b));
      I.iterations = static_cast<int>(I.cg.iterations());
      return x;
    }
    case SolverKind::LaggedCholmod: {
      Eigen::VectorXd x = I.lagged.solve(b);
      I.iterations = static_cast<int>(I.lagged.iterations());
      if (I.lagged.info() != Eigen::Success || I.iterations > 12) {
        // The old factor no longer fits: refactorise now and solve directly.
        I.llt.factorize(*I.A);
        ++I.factorizations;
        x = I.llt.solve(b);
      }
      return x;
    }
  }
  return {};
}

Eigen::MatrixXd SpdSolver::solve(const Eigen::MatrixXd& B) const {
  auto& I = *m_impl;
  // The direct factorisations solve every column at once; the iterative kinds one by one.
  if (I.kind == SolverKind::Cholmod || I.kind == SolverKind::CholmodSimplicial) {
    I.iterations = 0;
    return I.kind == SolverKind::Cholmod ? Eigen::MatrixXd(I.llt.solve(B)) : Eigen::MatrixXd(I.simplicial.solve(B));
  }
  Eigen::MatrixXd X(B.rows(), B.cols());
  for (Eigen::Index c = 0; c < B.cols(); ++c) X.col(c) = solve(Eigen::VectorXd(B.col(c)));
  return X;
}

bool SpdSolver::ok() const { return m_impl->ok; }
bool SpdSolver::analyzed() const { return m_impl->analyzed; }
SolverKind SpdSolver::kind() const { return m_impl->kind; }
int SpdSolver::last_iterations() const { return m_impl->iterations; }
int SpdSolver::factorizations() const { return m_impl->factorizations; }

}  // namespace vfit::linalg
