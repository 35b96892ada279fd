#pragma once
/// \file spd_solver.hpp
/// Sparse symmetric positive-definite solves with SuiteSparse CHOLMOD (supernodal Cholesky via
/// Eigen's CholmodSupport), behind a pimpl so that headers stay backend-free. The symbolic
/// analysis is done once per sparsity pattern; each numeric factorisation reuses it.
#include <Eigen/Sparse>

#include <memory>

namespace vfit::sim {

/// Which backend solves the system.
enum class SolverKind {
  Cholmod,  ///< supernodal Cholesky (CHOLMOD): exact, cost grows fast with the mesh size
  Pcg,      ///< conjugate gradient with a Jacobi preconditioner, warm-started (Eigen)
  /// Conjugate gradient preconditioned by a CHOLMOD factorisation of an earlier matrix of the
  /// same pattern ("lagged" factorisation): refactorised only when PCG needs more than a few
  /// iterations, so most steps cost a handful of triangular solves instead of a factorisation.
  LaggedCholmod,
};

class SpdSolver {
public:
  explicit SpdSolver(SolverKind kind = SolverKind::Cholmod, double pcg_tolerance = 1e-6);
  ~SpdSolver();
  SpdSolver(SpdSolver&&) noexcept;
  SpdSolver& operator=(SpdSolver&&) noexcept;

  /// Symbolic analysis of the pattern of `A` (lower triangle is read).
  void analyze(const Eigen::SparseMatrix<double>& A);
  /// Numeric factorisation; false when A is not positive definite (status, not exception, on this
  /// hot path).
  bool factorize(const Eigen::SparseMatrix<double>& A);
  /// Solves A x = b; for PCG, `guess` (if sized) warm-starts the iteration.
  Eigen::VectorXd solve(const Eigen::VectorXd& b, const Eigen::VectorXd& guess = {}) const;
  bool analyzed() const;
  SolverKind kind() const;
  /// PCG iterations of the last solve (0 for CHOLMOD).
  int last_iterations() const;
  /// Numeric factorisations done so far.
  int factorizations() const;

private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace vfit::sim
