#include "vfit/sim/spd_solver.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/IterativeLinearSolvers>

namespace vfit::sim {

struct SpdSolver::Impl {
  SolverKind kind;
  double tolerance;
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> llt;
  mutable Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::DiagonalPreconditioner<double>> cg;
  bool analyzed = false;
  mutable int iterations = 0;
};

SpdSolver::SpdSolver(SolverKind kind, double tol) : m_impl(std::make_unique<Impl>()) {
  m_impl->kind = kind;
  m_impl->tolerance = tol;
}
SpdSolver::~SpdSolver() = default;
SpdSolver::SpdSolver(SpdSolver&&) noexcept = default;
SpdSolver& SpdSolver::operator=(SpdSolver&&) noexcept = default;

void SpdSolver::analyze(const Eigen::SparseMatrix<double>& A) {
  if (m_impl->kind == SolverKind::Cholmod) m_impl->llt.analyzePattern(A);
  else m_impl->cg.analyzePattern(A);
  m_impl->analyzed = true;
}

bool SpdSolver::factorize(const Eigen::SparseMatrix<double>& A) {
  if (!m_impl->analyzed) analyze(A);
  if (m_impl->kind == SolverKind::Cholmod) {
    m_impl->llt.factorize(A);
    return m_impl->llt.info() == Eigen::Success;
  }
  m_impl->cg.setTolerance(m_impl->tolerance);
  m_impl->cg.setMaxIterations(2000);
  m_impl->cg.factorize(A);  // the Jacobi preconditioner; keeps a reference to A
  return m_impl->cg.info() == Eigen::Success;
}

Eigen::VectorXd SpdSolver::solve(const Eigen::VectorXd& b, const Eigen::VectorXd& guess) const {
  if (m_impl->kind == SolverKind::Cholmod) {
    m_impl->iterations = 0;
    return m_impl->llt.solve(b);
  }
  Eigen::VectorXd x = guess.size() == b.size() ? Eigen::VectorXd(m_impl->cg.solveWithGuess(b, guess))
                                               : Eigen::VectorXd(m_impl->cg.solve(b));
  m_impl->iterations = static_cast<int>(m_impl->cg.iterations());
  return x;
}

bool SpdSolver::analyzed() const { return m_impl->analyzed; }
SolverKind SpdSolver::kind() const { return m_impl->kind; }
int SpdSolver::last_iterations() const { return m_impl->iterations; }

}  // namespace vfit::sim
