#include "vfit/refine/refiner.hpp"

#include "vfit/core/timer.hpp"

#include "vfit/core/error.hpp"

#include "vfit/core/points_under_cloth.hpp"
#include "vfit/linalg/spd_solver.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <optional>

namespace vfit::refine {

namespace {
using Clock = std::chrono::steady_clock;

/// A sparse SPD matrix (lower triangle stored) whose values change between solves but whose
/// pattern does not: analysed once, factorised per solve (linalg::SpdSolver). Simplicial CHOLMOD
/// (no BLAS calls, less overhead) for both systems: they have one unknown per vertex, so even the
/// fine one is small and sparse. Measured (`build/bench/bench_predict`, T-shirt XL): the two
/// factorisations of a 5 cm refinement take 0.52 ms simplicial against 2.46 ms supernodal, of a
/// direct 34,840-vertex one 111 against 126 ms.
struct FixedPatternSolver {
  explicit FixedPatternSolver(linalg::SolverKind kind) : llt(kind) {}
  Eigen::SparseMatrix<double> base;  ///< the constant part
  Eigen::SparseMatrix<double> M;     ///< base + the changing part, same pattern
  linalg::SpdSolver llt;
  void set_base(Eigen::SparseMatrix<double> A) {
    base = std::move(A);
    base.makeCompressed();
    M = base;
    llt.analyze(M);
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

/// The contact points of a garment: its vertices, then the midpoint of every edge and the eighths
/// of every boundary edge (`edges`; kBoundaryEdgeFractions) and the centroid of every face
/// (`faces`), each a fixed convex combination of vertices (the rows of S).
Eigen::SparseMatrix<double, Eigen::RowMajor> contact_points(const RowMatrixX3i& F, int nv, bool edges, bool faces) {
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < nv; ++i) t.emplace_back(i, i, 1.0);
  int rows = nv;
  if (edges) {
    const RowMatrixX2i E = unique_edges(F);
    for (Eigen::Index e = 0; e < E.rows(); ++e, ++rows) {
      t.emplace_back(rows, E(e, 0), 0.5);
      t.emplace_back(rows, E(e, 1), 0.5);
    }
    // An open boundary (a hem, an armhole) has no face beyond it for a body point to meet: its
    // edges get points at every eighth of their length (after all the midpoints: row nv + e is
    // edge e's midpoint).
    const RowMatrixX2i Bd = boundary_edges(F);
    for (Eigen::Index e = 0; e < Bd.rows(); ++e)
      for (const double w : kBoundaryEdgeFractions) {
        t.emplace_back(rows, Bd(e, 0), w);
        t.emplace_back(rows, Bd(e, 1), 1 - w);
        ++rows;
      }
  }
  if (faces)
    for (Eigen::Index f = 0; f < F.rows(); ++f, ++rows)
      for (int k = 0; k < 3; ++k) t.emplace_back(rows, F(f, k), 1.0 / 3.0);
  Eigen::SparseMatrix<double, Eigen::RowMajor> S(rows, nv);
  S.setFromTriplets(t.begin(), t.end());
  return S;
}

/// The (value index, weight) pairs that activating a point with weights `w` (over the system's
/// unknowns) adds to the lower triangle of `solver`'s matrix, times w_p.
template <typename Solver>
std::vector<std::pair<int, double>> point_terms(const Solver& solver, const std::vector<std::pair<int, double>>& w) {
  std::vector<std::pair<int, double>> out;
  for (const auto& [a, wa] : w)
    for (const auto& [b, wb] : w)
      if (a >= b) out.emplace_back(solver.index(a, b), wa * wb);
  return out;
}
}  // namespace

struct Refiner::Impl {
  RefineOptions opt;
  int nv = 0;
  Eigen::SparseMatrix<double> M0;  ///< w_s L + w_d I (full, symmetric): the displacement energy
  Eigen::SparseMatrix<double, Eigen::RowMajor> S;  ///< contact points × vertices (contact_points)
  BodyProximity proximity;
  // Fine (direct) path: M = M0 + w_p Σ_{q∈A} s_qᵀ s_q.
  FixedPatternSolver fine{linalg::SolverKind::CholmodSimplicial};
  // Two-level path: K = Pᵀ M0 P + w_p Σ_{q∈A} (s_q P)ᵀ (s_q P).
  std::optional<Eigen::SparseMatrix<double>> P;
  FixedPatternSolver coarse{linalg::SolverKind::CholmodSimplicial};
  /// For each contact point, the (value index, weight product) pairs its activation adds.
  std::vector<std::vector<std::pair<int, double>>> terms;
  RowMatrixX3i F;  ///< garment faces (body points, RefineOptions::body_points)
  /// Per face, the contact-point rows of its three edges' midpoints (edge points), else empty.
  std::vector<std::array<int, 3>> face_edge_rows;
  Eigen::SparseMatrix<double, Eigen::RowMajor> P_rows;  ///< P by rows (two-level path)

  /// A body point's weights over the system's unknowns: the face's vertices, or their coarse rows.
  std::vector<std::pair<int, double>> body_point_weights(const PointUnderCloth& b) const {
    std::vector<std::pair<int, double>> w;
    for (int k = 0; k < 3; ++k) {
      const int v = F(b.face, k);
      if (!P) {
        w.emplace_back(v, b.weights[k]);
        continue;
      }
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(P_rows, v); it; ++it) {
        const int c = static_cast<int>(it.col());
        auto found = std::find_if(w.begin(), w.end(), [&](const auto& e) { return e.first == c; });
        if (found == w.end())
          w.emplace_back(c, b.weights[k] * it.value());
        else
          found->second += b.weights[k] * it.value();
      }
    }
    return w;
  }

  Impl(const RowMatrixX3i& gf, const RowMatrixX3i& bf, const RefineOptions& o, const Eigen::SparseMatrix<double>* cs)
      : opt(o), proximity(bf), F(gf) {
    nv = gf.size() ? gf.maxCoeff() + 1 : 0;
    // A body point's vertices share a face; the pattern holds every such pair only through the
    // edge midpoints' terms in the two-level path, so body points need them there.
    if (o.body_points && cs && !o.edge_points)
      throw InputError("refine: body points on the two-level path need the edge points (RefineOptions::edge_points)");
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
    S = contact_points(gf, nv, o.edge_points, o.face_points);
    if (o.edge_points) {
      std::map<std::pair<int, int>, int> row_of;
      for (int e = 0; e < E.rows(); ++e) row_of[std::minmax(E(e, 0), E(e, 1))] = nv + e;
      face_edge_rows.resize(static_cast<size_t>(gf.rows()));
      for (int f = 0; f < gf.rows(); ++f)
        for (int k = 0; k < 3; ++k) face_edge_rows[f][k] = row_of.at(std::minmax(gf(f, k), gf(f, (k + 1) % 3)));
    }
    auto weights = [&](int q, const Eigen::SparseMatrix<double, Eigen::RowMajor>& A) {
      std::vector<std::pair<int, double>> w;
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(A, q); it; ++it)
        w.emplace_back(static_cast<int>(it.col()), it.value());
      return w;
    };
    terms.resize(S.rows());
    if (!cs) {
      // A point's vertices share a face, so every pair is an edge of M0's pattern.
      fine.set_base(lower(M0));
      for (int q = 0; q < S.rows(); ++q) terms[q] = point_terms(fine, weights(q, S));
      return;
    }
    if (cs->rows() != nv) throw InputError("refine: the coarse space has " + std::to_string(cs->rows()) + " rows, the garment " + std::to_string(nv) + " vertices");
    P = *cs;
    P_rows = *cs;
    // (S P)ᵀ (S P) has the pattern of any Σ_A (s_q P)ᵀ (s_q P); adding it with weight 0 keeps
    // every entry the active set can touch in the analysed pattern.
    const Eigen::SparseMatrix<double, Eigen::RowMajor> SP = S * (*P);
    Eigen::SparseMatrix<double> K = Eigen::SparseMatrix<double>(P->transpose()) * M0 * (*P);
    const Eigen::SparseMatrix<double> SPc = SP;
    K += 0.0 * Eigen::SparseMatrix<double>(Eigen::SparseMatrix<double>(SPc.transpose()) * SPc);
    coarse.set_base(lower(K));
    for (int q = 0; q < S.rows(); ++q) terms[q] = point_terms(coarse, weights(q, SP));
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
  std::shared_ptr<const BodySurface> surface = m->proximity.surface(body);
  const double t_surface = seconds_since(t0);
  RefineResult r = refine(surface, Yhat);
  r.time += t_surface;
  r.time_proximity += t_surface;
  return r;
}

RefineResult Refiner::refine(const std::shared_ptr<const BodySurface>& surface, const RowMatrixX3d& Yhat) {
  const auto t0 = Clock::now();
  if (!surface) throw Error("refine: no body surface");
  const RowMatrixX3d& body = surface->V;
  if (Yhat.rows() != m->nv)
    throw InputError("refine: the garment has " + std::to_string(Yhat.rows()) + " vertices, the refiner's topology " +
                     std::to_string(m->nv));
  if (!Yhat.allFinite()) throw InputError("refine: non-finite garment positions");
  if (!body.allFinite()) throw InputError("refine: non-finite body positions");
  const RefineOptions& o = m->opt;
  const double reach = std::max(o.clearance, o.point_clearance);
  const int nq = static_cast<int>(m->S.rows());
  // ε of contact point q: the vertices' clearance, or the edge and face points' own.
  auto eps = [&](int q) { return q < m->nv ? o.clearance : o.point_clearance; };
  RefineResult r;
  r.garment = Yhat;
  auto tq = Clock::now();
  m->proximity.set_body(surface);
  const RowMatrixX3d Qhat = m->S * Yhat;  // the contact points of the prediction
  RowMatrixX3d Q = Qhat;
  Proximity px;
  // Queries contact points `rows`: the vertices first, then each edge or face point unless its
  // vertices prove it far: when every vertex v of the point q is outside with a distance bound
  // b_v, then d(q) ≥ b_v − |q − v| along the segment from v, and if that exceeds the reach for
  // some v the whole segment, q included, stays outside and out of reach.
  auto query_points = [&](const std::vector<int>& rows) {
    std::vector<int> vertex_rows, point_rows;
    for (int q : rows) (q < m->nv ? vertex_rows : point_rows).push_back(q);
    m->proximity.update(Q, reach, vertex_rows, px);
    std::vector<int> near;
    for (int q : point_rows) {
      double lb = -1;
      bool outside = true;
      int first = -1;
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(m->S, q); it; ++it) {
        const int v = static_cast<int>(it.col());
        if (first < 0) first = v;
        outside = outside && px.distance[v] > 0;
        lb = std::max(lb, px.bound[v] - (Q.row(q) - Q.row(v)).norm());
      }
      if (outside && lb > reach) {
        px.distance[q] = std::numeric_limits<double>::infinity();
        px.bound[q] = lb;
      } else {
        m->proximity.share_hint(q, first);
        near.push_back(q);
      }
    }
    m->proximity.update(Q, reach, near, px);
  };
  {
    // The first query of this refiner seeds every row's hint (BodyProximity::update).
    px.distance = Eigen::VectorXd::Constant(nq, std::numeric_limits<double>::infinity());
    px.point.resize(nq, 3);
    px.normal.resize(nq, 3);
    px.bound = Eigen::VectorXd::Zero(nq);
    m->proximity.update(Q, reach, {}, px);
    std::vector<int> all(nq);
    std::iota(all.begin(), all.end(), 0);
    query_points(all);
  }
  r.time_proximity += seconds_since(tq);
  // Body points (RefineOptions::body_points): body vertices the faces of Y do not clear.
  const RowMatrixX3d& BN = m->proximity.body_normals();
  // `moved` (per vertex): only the faces with a moved vertex are searched, the others' points
  // (`kept`, found before on unmoved faces) carried over; the body does not move.
  auto find_body_points = [&](const RowMatrixX3d& Y, const std::vector<char>* moved = nullptr,
                              const std::vector<PointUnderCloth>* kept = nullptr) {
    std::vector<PointUnderCloth> found;
    if (!o.body_points) return found;
    auto face_moved = [&](int f) {
      return !moved || (*moved)[m->F(f, 0)] || (*moved)[m->F(f, 1)] || (*moved)[m->F(f, 2)];
    };
    const auto tb = Clock::now();
    PointsUnderClothOptions po;
    po.clearance = o.point_clearance;
    po.depth = 0.005;  // a feature through a face by more than 5 mm has pushed a vertex or midpoint in too
    std::vector<int> faces, seeds;
    const bool edge_seeds = !m->face_edge_rows.empty();
    // A face can hide a body vertex only if one of its corners is within the face's reach (plus the
    // clearance and the depth searched) of the body; px.bound bounds that. The reach: every point
    // of a triangle is within its circumradius of a corner if it is acute, within half its longest
    // edge otherwise, so within longest / √3 (the equilateral case) of one. (Half the longest edge,
    // as before, missed a body vertex under the middle of an equilateral face.)
    for (int f = 0; f < m->F.rows(); ++f) {
      if (!face_moved(f)) continue;
      double longest = 0, nearest = std::numeric_limits<double>::infinity();
      for (int k = 0; k < 3; ++k) {
        const int a = m->F(f, k), b = m->F(f, (k + 1) % 3);
        longest = std::max(longest, (Y.row(a) - Y.row(b)).norm());
        nearest = std::min(nearest, px.bound[a]);
      }
      if (!(nearest < longest / std::sqrt(3.0) + o.point_clearance + po.depth)) continue;
      faces.push_back(f);
      // The flood starts from the body vertices nearest the face's corners and edge midpoints.
      for (int k = 0; k < 3; ++k) seeds.push_back(m->proximity.nearest_vertex(m->F(f, k)));
      if (edge_seeds)
        for (int k = 0; k < 3; ++k) seeds.push_back(m->proximity.nearest_vertex(m->face_edge_rows[f][k]));
    }
    found = points_under_cloth(Y, m->F, faces, body, BN, m->proximity.vertex_neighbours(), seeds, edge_seeds ? 6 : 3, po);
    if (kept)
      for (const auto& b : *kept)
        if (!face_moved(b.face)) found.push_back(b);
    r.time_proximity += seconds_since(tb);
    return found;
  };
  auto distinct_body_vertices = [](const std::vector<PointUnderCloth>& b) {
    std::vector<int> v;
    for (const auto& p : b) v.push_back(p.body_vertex);
    std::sort(v.begin(), v.end());
    return static_cast<int>(std::unique(v.begin(), v.end()) - v.begin());
  };
  std::vector<PointUnderCloth> bp = find_body_points(Yhat);
  r.body_points_before = distinct_body_vertices(bp);
  // Re-queries after a solve only visit points that may now be within reach: those that were
  // inside or close, and those that moved by more than their margin (a lower bound of their
  // distance beyond reach) since their last query.
  Eigen::VectorXd margin(nq);  // how far beyond reach each point was at its last query (lower bound)
  auto margin_of = [&](int q) { return px.distance[q] < reach ? -1.0 : px.bound[q] - reach; };  // inside or close: always re-query
  for (int q = 0; q < nq; ++q) margin[q] = margin_of(q);
  RowMatrixX3d last = Qhat;
  for (int i = 0; i < m->nv; ++i) {
    r.inside_before += px.distance[i] < 0;
    r.close_before += px.distance[i] < o.clearance;
  }
  int close_points = 0;
  for (int q = 0; q < nq; ++q) close_points += px.distance[q] < eps(q);
  r.close_points_before = close_points;
  if (close_points == 0 && bp.empty()) {
    r.time = seconds_since(t0);
    return r;
  }
  auto requery = [&](const std::vector<int>& rows) {
    tq = Clock::now();
    query_points(rows);
    for (int q : rows) margin[q] = margin_of(q);
    for (int q : rows) last.row(q) = Q.row(q);
    r.time_proximity += seconds_since(tq);
  };
  std::vector<char> active(nq, 0);
  RowMatrixX3d T = Qhat;  // targets of the active points
  // Active body points (weights frozen when first found, keyed by body vertex and face), their
  // targets, and the matrix entries each adds (point_terms, found once when it becomes active).
  std::vector<PointUnderCloth> body_active;
  std::vector<Eigen::Vector3d> body_target;
  std::vector<std::vector<std::pair<int, double>>> body_terms;
  std::map<std::pair<int, int>, size_t> body_index;
  auto body_point_position = [&](const PointUnderCloth& b, const RowMatrixX3d& Y) {
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) x += b.weights[k] * Y.row(m->F(b.face, k)).transpose();
    return x;
  };
  for (int it = 0; it < o.iterations; ++it) {
    bool changed = false, inside = false;
    // Body points: a new one is held point_clearance above its body vertex; one found before and
    // clear now stays where it is.
    std::vector<char> seen(body_active.size(), 0);
    for (const auto& b : bp) {
      const Eigen::Vector3d target = body.row(b.body_vertex).transpose() + o.point_clearance * BN.row(b.body_vertex).transpose();
      inside |= b.height < 0;
      const auto [slot, added] = body_index.try_emplace({b.body_vertex, b.face}, body_active.size());
      if (added) {
        body_active.push_back(b);
        body_target.push_back(target);
        body_terms.push_back(m->P ? point_terms(m->coarse, m->body_point_weights(b)) : point_terms(m->fine, m->body_point_weights(b)));
        seen.push_back(1);
        changed = true;
      } else {
        // Move the held point along its frozen weights' line to the new target.
        body_target[slot->second] = target + (body_point_position(body_active[slot->second], r.garment) -
                                              body_point_position(b, r.garment));
        seen[slot->second] = 1;
      }
    }
    for (size_t k = 0; k < body_active.size(); ++k)
      if (!seen[k]) body_target[k] = body_point_position(body_active[k], r.garment);
    for (int q = 0; q < nq; ++q) {
      inside |= px.distance[q] < 0;
      if (px.distance[q] < eps(q)) {
        T.row(q) = px.point.row(q) + eps(q) * px.normal.row(q);
        changed |= !active[q];
        active[q] = 1;
      } else if (active[q]) {
        T.row(q) = Q.row(q);
      }
    }
    if (!changed && !inside && it > 0) break;
    const auto tf = Clock::now();
    auto load = [&](auto& solver) {
      std::copy(solver.base.valuePtr(), solver.base.valuePtr() + solver.base.nonZeros(), solver.M.valuePtr());
      double* v = solver.M.valuePtr();
      for (int q = 0; q < nq; ++q)
        if (active[q])
          for (const auto& [k, w] : m->terms[q]) v[k] += o.w_penetration * w;
      for (const auto& terms : body_terms)
        for (const auto& [k, w] : terms) v[k] += o.w_penetration * w;
      if (!solver.llt.factorize(solver.M)) throw Error("refine: the system is not positive definite");
    };
    if (m->P)
      load(m->coarse);
    else
      load(m->fine);
    r.time_factor += seconds_since(tf);
    const auto ts = Clock::now();
    // Σ_{q∈A} s_qᵀ w_p (T_q − q̂): the pull of the active points, on the vertices.
    RowMatrixX3d f = RowMatrixX3d::Zero(nq, 3);
    for (int q = 0; q < nq; ++q)
      if (active[q]) f.row(q) = o.w_penetration * (T.row(q) - Qhat.row(q));
    RowMatrixX3d pull = m->S.transpose() * f;
    for (size_t k = 0; k < body_active.size(); ++k) {
      const auto& b = body_active[k];
      const Eigen::Vector3d g = o.w_penetration * (body_target[k] - body_point_position(b, Yhat));
      for (int c = 0; c < 3; ++c) pull.row(m->F(b.face, c)) += b.weights[c] * g.transpose();
    }
    if (m->P) {
      // Coarse displacement z: (Pᵀ M0 P + w_p Σ (s_q P)ᵀ(s_q P)) z = Pᵀ pull.
      const RowMatrixX3d z = m->coarse.llt.solve(Eigen::MatrixXd(m->P->transpose() * pull));
      r.garment = Yhat + (*m->P) * z;
    } else {
      // Displacement u: (M0 + w_p Σ s_qᵀ s_q) u = pull (the prediction is M0's rest: u = 0).
      r.garment = Yhat + RowMatrixX3d(m->fine.llt.solve(Eigen::MatrixXd(pull)));
    }
    r.time_solve += seconds_since(ts);
    ++r.solves;
    Q = m->S * r.garment;
    std::vector<int> rows;
    for (int q = 0; q < nq; ++q)
      if (margin[q] < 0 || (Q.row(q) - last.row(q)).norm() >= margin[q]) rows.push_back(q);
    requery(rows);
    bp = find_body_points(r.garment);
  }
  {
    // The fine residual: every point still closer than ε goes out to ε along the body normal by
    // moving its vertices (a vertex wanted by several points takes the longest push); moved points
    // are queried again (a vertex deep inside may need a second push once its nearest body point
    // is found from outside, and in a fold such as the armpit a push out of one surface can land
    // in the other), at most ten rounds.
    std::vector<char> moved_vertex(m->nv, 0);  // the vertices the last round moved
    bool settled = false;
    for (int round = 0; round < 10; ++round) {
      RowMatrixX3d push = RowMatrixX3d::Zero(m->nv, 3);
      Eigen::VectorXd length = Eigen::VectorXd::Zero(m->nv);
      bool any = false;
      if (round > 0) bp = find_body_points(r.garment, &moved_vertex, &bp);
      // A body point moves out with its whole face (the face's vertices along the body normal).
      for (const auto& b : bp) {
        any = true;
        // 1 µm beyond ε, so that rounding does not leave it reading as just under ε.
        const double d = o.point_clearance + 1e-6 - b.height;
        for (int c = 0; c < 3; ++c) {
          const int v = m->F(b.face, c);
          if (d > length(v)) {
            length(v) = d;
            push.row(v) = d * BN.row(b.body_vertex);
          }
        }
      }
      for (int q = 0; q < nq; ++q) {
        if (!(px.distance[q] < eps(q))) continue;
        any = true;
        // The push is along the interpolated body normal n, which leaves the true surface normal
        // by an angle θ, so the distance grows at rate cos θ = |n · a| / |a| (a: from the
        // closest point to the contact point, the distance's gradient up to its sign); pushed by
        // the deficit alone, a point would stay short by (1 − cos θ) of it and be pushed again
        // in the next round, and the next (a geometric series of ever smaller pushes).
        const Eigen::RowVector3d away = last.row(q) - px.point.row(q);
        const double an = away.norm();
        const double rate = an > 1e-9 ? std::max(0.5, std::abs(away.dot(px.normal.row(q))) / an) : 1.0;
        const double d = (eps(q) - px.distance[q]) / rate;
        for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(m->S, q); it; ++it)
          if (d > length(it.col())) {
            length(it.col()) = d;
            push.row(it.col()) = d * px.normal.row(q);
          }
      }
      if (!any) {
        settled = true;
        break;
      }
      ++r.projection_rounds;
      std::fill(moved_vertex.begin(), moved_vertex.end(), 0);
      for (int i = 0; i < m->nv; ++i)
        if (length(i) > 0) {
          r.garment.row(i) += push.row(i);
          moved_vertex[i] = 1;
          ++r.projected;
        }
      Q = m->S * r.garment;
      std::vector<int> moved;
      for (int q = 0; q < nq; ++q) {
        bool touched = false;
        for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(m->S, q); it && !touched; ++it)
          touched = moved_vertex[it.col()];
        if (touched) moved.push_back(q);
      }
      const std::vector<double> wanted = [&] {
        std::vector<double> w(moved.size());
        for (size_t k = 0; k < moved.size(); ++k) w[k] = px.distance[moved[k]];
        return w;
      }();
      requery(moved);
      // Within rounding, a point just pushed out to ε reads as at ε: not moved again.
      for (size_t k = 0; k < moved.size(); ++k) {
        const int q = moved[k];
        if (wanted[k] < eps(q) && px.distance[q] > eps(q) - 1e-9) px.distance[q] = std::max(px.distance[q], eps(q));
      }
    }
    if (!settled) bp = find_body_points(r.garment, &moved_vertex, &bp);
  }
  r.body_points_after = distinct_body_vertices(bp);
  for (int i = 0; i < m->nv; ++i) r.inside_after += px.distance[i] < 0;
  for (int q = 0; q < nq; ++q) {
    r.active += active[q];
    r.close_points_after += px.distance[q] < eps(q);
  }
  r.time = seconds_since(t0);
  return r;
}

}  // namespace vfit::refine
