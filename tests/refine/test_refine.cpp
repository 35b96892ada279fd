#include "vfit/body/body_model.hpp"
#include "vfit/body/body_shape.hpp"
#include "vfit/core/error.hpp"
#include "vfit/refine/body_proximity.hpp"
#include "vfit/refine/refiner.hpp"
#include "vfit/sim/collider.hpp"
#include "vfit/core/paths.hpp"
#include "vfit/core/triangle_closest_point.hpp"
#include "vfit/sim/drape.hpp"
#include "vfit/sim/placement.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <random>

using namespace vfit;

namespace {
/// The default body, and a tight "garment": the band of the body's surface between 55 % and
/// 70 % of its height and within 17 cm of the mid-plane (waist and belly, no arms), 1 cm out
/// along the normals.
struct Scene {
  body::Body body = body::BodyModel::shipped().build(body::BodyParams{});
  TriMesh garment;
  Scene() {
    const RowMatrixX3d N = vertex_normals(body.skin.V, body.skin.F);
    const double h = body.skin.V.col(1).maxCoeff();
    auto in_band = [&](int v) {
      return body.skin.V(v, 1) > 0.55 * h && body.skin.V(v, 1) < 0.7 * h && std::abs(body.skin.V(v, 0)) < 0.17;
    };
    std::vector<int> map(body.skin.V.rows(), -1);
    std::vector<Eigen::RowVector3i> faces;
    std::vector<Eigen::RowVector3d> verts;
    for (int f = 0; f < body.skin.F.rows(); ++f) {
      const auto t = body.skin.F.row(f);
      if (!in_band(t[0]) || !in_band(t[1]) || !in_band(t[2])) continue;
      Eigen::RowVector3i g;
      for (int k = 0; k < 3; ++k) {
        if (map[t[k]] < 0) {
          map[t[k]] = static_cast<int>(verts.size());
          verts.push_back(body.skin.V.row(t[k]) + 0.01 * N.row(t[k]));
        }
        g[k] = map[t[k]];
      }
      faces.push_back(g);
    }
    garment.V.resize(static_cast<Eigen::Index>(verts.size()), 3);
    garment.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
    for (size_t i = 0; i < verts.size(); ++i) garment.V.row(static_cast<Eigen::Index>(i)) = verts[i];
    for (size_t i = 0; i < faces.size(); ++i) garment.F.row(static_cast<Eigen::Index>(i)) = faces[i];
  }
  /// Pushes the garment vertices within `radius` of the belly 2 cm into the body.
  RowMatrixX3d dented(double radius = 0.05) const {
    const RowMatrixX3d N = vertex_normals(body.skin.V, body.skin.F);
    // The belly: the most forward (+z) skin point at 60 % of the height.
    int belly = 0;
    double best = -1e9;
    const double h = body.skin.V.col(1).maxCoeff();
    for (int i = 0; i < body.skin.V.rows(); ++i)
      if (std::abs(body.skin.V(i, 1) - 0.6 * h) < 0.02 && std::abs(body.skin.V(i, 0)) < 0.05 && body.skin.V(i, 2) > best) {
        best = body.skin.V(i, 2);
        belly = i;
      }
    RowMatrixX3d Y = garment.V;
    const Eigen::RowVector3d centre = body.skin.V.row(belly);
    const RowMatrixX3d GN = vertex_normals(garment.V, garment.F);
    for (int i = 0; i < Y.rows(); ++i)
      if ((garment.V.row(i) - centre).norm() < radius) Y.row(i) -= 0.03 * GN.row(i);
    (void)N;
    return Y;
  }
};
const Scene& scene() {
  static const Scene s;
  return s;
}
int inside(const RowMatrixX3d& Y) {
  static const sim::MeshCollider collider(scene().body.skin);
  return sim::count_penetrations(Y, collider);
}
double deviation(const RowMatrixX3d& Y, const RowMatrixX3d& P) { return (Y - P).squaredNorm(); }
double edge_deviation(const RowMatrixX3d& Y, const RowMatrixX3d& P, const RowMatrixX3i& F) {
  const RowMatrixX2i E = unique_edges(F);
  double s = 0;
  for (int e = 0; e < E.rows(); ++e)
    s += ((Y.row(E(e, 0)) - Y.row(E(e, 1))) - (P.row(E(e, 0)) - P.row(E(e, 1)))).squaredNorm();
  return s;
}
}  // namespace

// The closest point of a triangle (Ericson's Voronoi regions) against CGAL's projection, on
// random triangles (some needle-thin) and points in every region: vertex, edge and interior.
TEST(TriangleClosestPoint, MatchesCgalsProjection) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  auto rnd = [&] { return Eigen::Vector3d(u(rng), u(rng), u(rng)); };
  auto pt = [](const Eigen::Vector3d& v) { return K::Point_3(v.x(), v.y(), v.z()); };
  int regions[3] = {0, 0, 0};  // at a vertex, on an edge, inside
  double worst = 0;
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Vector3d a = rnd(), b = rnd(), c = k % 10 == 0 ? Eigen::Vector3d(a + 1e-3 * rnd() + 0.5 * (b - a)) : rnd();
    const Eigen::Vector3d p = 2 * rnd();
    const Eigen::Vector3d q = closest_point_on_triangle(p, a, b, c);
    const K::Point_3 r = K::Construct_projected_point_3()(K::Triangle_3(pt(a), pt(b), pt(c)), pt(p));
    worst = std::max(worst, (q - Eigen::Vector3d(r.x(), r.y(), r.z())).norm());
    const double at_vertex = std::min({(q - a).norm(), (q - b).norm(), (q - c).norm()});
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const bool inside = std::abs((p - q).normalized().dot(n.normalized())) > 1 - 1e-9;
    ++regions[at_vertex < 1e-12 ? 0 : inside ? 2 : 1];
  }
  EXPECT_LT(worst, 1e-9);
  for (int r : regions) EXPECT_GT(r, 500);
  // Degenerate triangles (collinear corners, a repeated corner): the nearest point of their edges.
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(2, 0, 0), p(0.5, 1, 0);
  EXPECT_LT((closest_point_on_triangle(p, a, b, c) - Eigen::Vector3d(0.5, 0, 0)).norm(), 1e-12);
  EXPECT_LT((closest_point_on_triangle(p, c, a, b) - Eigen::Vector3d(0.5, 0, 0)).norm(), 1e-12);
  EXPECT_LT((closest_point_on_triangle(Eigen::Vector3d(3, 1, 0), a, a, c) - c).norm(), 1e-12);
  EXPECT_TRUE(closest_point_on_triangle(p, a, a, a).isApprox(a));
}

TEST(BodyProximity, MatchesTheExactAabbTreeDistance) {
  const auto& s = scene();
  refine::BodyProximity prox(s.body.skin.F);
  const sim::MeshCollider exact(s.body.skin);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.02, 0.02);
  // Points within 2 cm of the garment band's skin (where garments are).
  RowMatrixX3d Y(2000, 3);
  for (int i = 0; i < Y.rows(); ++i) Y.row(i) = s.garment.V.row((i * 6007) % s.garment.V.rows()) + Eigen::RowVector3d(u(rng), u(rng), u(rng));
  const auto p = prox.query(s.body.skin.V, Y, 1.0);
  int agree = 0;
  double worst = 0;
  for (int i = 0; i < Y.rows(); ++i) {
    sim::Contact c;
    ASSERT_TRUE(exact.query(Y.row(i).transpose(), 1.0, c));
    const double err = std::abs(std::abs(p.distance[i]) - std::abs(c.distance));
    worst = std::max(worst, err);
    agree += err < 1e-9 && (p.distance[i] < 0) == (c.distance < 0);
  }
  EXPECT_GE(agree, 0.99 * Y.rows()) << "worst distance error " << worst;
  EXPECT_LT(worst, 0.003);
}

TEST(BodyProximity, HintsFromAnotherBodyAndASharedSurfaceGiveTheFreshQuerysAnswer) {
  const auto& s = scene();
  const RowMatrixX3d& Y = s.garment.V;
  refine::BodyProximity fresh(s.body.skin.F);
  const auto expected = fresh.query(s.body.skin.V, Y, 0.01);
  // Another body (the skin shifted by 2 cm and scaled by 3 %) queried first, its hints kept; then
  // the body's surface computed once by a third proximity and set on this one.
  refine::BodyProximity prox(s.body.skin.F);
  RowMatrixX3d other = 1.03 * s.body.skin.V;
  other.col(0).array() += 0.02;
  prox.query(other, Y, 0.01);
  const std::vector<int> kept = prox.hints();
  ASSERT_EQ(static_cast<Eigen::Index>(kept.size()), Y.rows());
  refine::BodyProximity third(s.body.skin.F);
  const auto surface = third.surface(s.body.skin.V);
  prox.set_body(surface);
  prox.set_hints(kept);
  const auto p = prox.query(Y, 0.01);
  int same = 0;
  for (int i = 0; i < Y.rows(); ++i)
    same += (std::isinf(p.distance[i]) && std::isinf(expected.distance[i])) || std::abs(p.distance[i] - expected.distance[i]) < 1e-12;
  EXPECT_GE(same, Y.rows() - Y.rows() / 100) << "of " << Y.rows();
  EXPECT_EQ(prox.body_normals(), fresh.body_normals());
  // A refiner on the shared surface gives what it gives on the positions.
  refine::Refiner a(s.garment.F, s.body.skin.F), b(s.garment.F, s.body.skin.F);
  const RowMatrixX3d dented = s.dented();
  EXPECT_EQ(a.refine(surface, dented).garment, b.refine(s.body.skin.V, dented).garment);
  // Bad input.
  EXPECT_THROW(prox.set_hints({-1}), Error);
  EXPECT_THROW(prox.set_hints({static_cast<int>(s.body.skin.V.rows())}), Error);
  EXPECT_THROW(prox.surface(s.body.skin.V.topRows(10)), InputError);
  EXPECT_THROW(prox.set_body(std::shared_ptr<const refine::BodySurface>()), InputError);
}

TEST(Refiner, APlantedPenetrationIsRemoved) {
  const auto& s = scene();
  const RowMatrixX3d Y = s.dented();
  ASSERT_GT(inside(Y), 20);
  refine::Refiner r(s.garment.F, s.body.skin.F);
  const auto out = r.refine(s.body.skin.V, Y);
  EXPECT_GT(out.inside_before, 20);
  EXPECT_EQ(out.inside_after, 0);
  EXPECT_EQ(inside(out.garment), 0);
  // Far (> 25 cm, the back of the band) from the dent the garment moved by less than 5 % of the dent's depth (the
  // smoothness term spreads the push around the closed band).
  int moved_far = 0;
  const RowMatrixX3d& G = s.garment.V;
  for (int i = 0; i < Y.rows(); ++i) {
    double nearest_dent = 1e9;
    for (int j = 0; j < Y.rows(); ++j)
      if ((Y.row(j) - G.row(j)).norm() > 0) nearest_dent = std::min(nearest_dent, (G.row(i) - G.row(j)).norm());
    if (nearest_dent > 0.25 && (out.garment.row(i) - Y.row(i)).norm() > 1.5e-3) ++moved_far;  // 5 % of the 3 cm dent
  }
  EXPECT_EQ(moved_far, 0) << out.active << " active, " << out.close_before << " close before, solves " << out.solves;
}

TEST(Refiner, AGarmentAlreadyOutsideIsReturnedUnchanged) {
  const auto& s = scene();
  refine::Refiner r(s.garment.F, s.body.skin.F);
  const auto out = r.refine(s.body.skin.V, s.garment.V);
  EXPECT_EQ(out.close_before, 0);
  EXPECT_EQ(out.solves, 0);
  EXPECT_EQ(out.garment, s.garment.V);
}

TEST(Refiner, EachWeightPullsTowardsItsOwnTerm) {
  const auto& s = scene();
  const RowMatrixX3d Y = s.dented();
  auto run = [&](double wp, double ws, double wd) {
    refine::RefineOptions o;
    o.iterations = 1;  // one solve: the same active set in every variant
    o.edge_points = false;  // the residual below is the vertex term's (edge points have their own ε)
    o.w_penetration = wp;
    o.w_smoothness = ws;
    o.w_damping = wd;
    refine::Refiner r(s.garment.F, s.body.skin.F, o);
    return r.refine(s.body.skin.V, Y).garment;
  };
  const RowMatrixX3d base = run(1e3, 10, 1), damp = run(1e3, 10, 10), smooth = run(1e3, 100, 1), pen = run(1e4, 10, 1);
  EXPECT_LT(deviation(damp, Y), deviation(base, Y));
  EXPECT_LT(edge_deviation(smooth, Y, s.garment.F), edge_deviation(base, Y, s.garment.F));
  // The penetration term: the active vertices' distance to their targets p + ε n.
  refine::BodyProximity prox(s.body.skin.F);
  const auto px = prox.query(s.body.skin.V, Y, 1.0);
  auto residual = [&](const RowMatrixX3d& X) {
    double r = 0;
    for (int i = 0; i < Y.rows(); ++i)
      if (px.distance[i] < 0.003) r += (X.row(i) - (px.point.row(i) + 0.003 * px.normal.row(i))).squaredNorm();
    return r;
  };
  EXPECT_LT(residual(pen), residual(base));
}

// RefineOptions::point_clearance: the vertices end at least `clearance` from the body, the edge
// midpoints at least `point_clearance` (exact distances from the AABB tree): a planted dent
// refined with the midpoints' ε at 1.5 mm and at 3 mm.
TEST(Refiner, EdgePointsKeepTheirOwnClearance) {
  const auto& s = scene();
  const RowMatrixX3d Y = s.dented();
  const sim::MeshCollider collider(s.body.skin);
  auto refine_with = [&](double point_clearance) {
    refine::RefineOptions o;
    o.point_clearance = point_clearance;
    return refine::Refiner(s.garment.F, s.body.skin.F, o).refine(s.body.skin.V, Y).garment;
  };
  auto distance = [&](const Eigen::Vector3d& p) {
    sim::Contact c;
    return collider.query(p, 1.0, c) ? c.distance : 1.0;
  };
  auto min_distances = [&](const RowMatrixX3d& X) {
    double dv = 1, de = 1;
    for (int i = 0; i < X.rows(); ++i) dv = std::min(dv, distance(X.row(i).transpose()));
    for (int f = 0; f < s.garment.F.rows(); ++f)
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d m = 0.5 * (X.row(s.garment.F(f, k)) + X.row(s.garment.F(f, (k + 1) % 3))).transpose();
        de = std::min(de, distance(m));
      }
    return std::make_pair(dv, de);
  };
  const RowMatrixX3d low = refine_with(0.0015), full = refine_with(0.003);
  const auto [v_low, e_low] = min_distances(low);
  const auto [v_full, e_full] = min_distances(full);
  std::printf("closest vertex / edge midpoint: %.2f / %.2f mm (midpoint ε 1.5 mm), %.2f / %.2f mm (3 mm)\n", 1000 * v_low,
              1000 * e_low, 1000 * v_full, 1000 * e_full);
  EXPECT_GT(v_low, 0.003 - 1e-4);
  EXPECT_GT(v_full, 0.003 - 1e-4);
  EXPECT_GT(e_low, 0.0015 - 1e-4);
  EXPECT_GT(e_full, 0.0025);  // the projection's ten rounds leave a few midpoints short of 3 mm
  EXPECT_LT(e_low, e_full) << "the lower midpoint clearance is used";
}

TEST(Refiner, BadInputsAreRejected) {
  const auto& s = scene();
  refine::Refiner r(s.garment.F, s.body.skin.F);
  EXPECT_THROW(r.refine(s.body.skin.V, s.garment.V.topRows(100)), InputError);
  RowMatrixX3d bad = s.garment.V;
  bad(5, 1) = std::nan("");
  EXPECT_THROW(r.refine(s.body.skin.V, bad), InputError);
  EXPECT_THROW(r.refine(s.body.skin.V.topRows(100), s.garment.V), InputError);
}

// Contact points on the edges (RefineOptions::edge_points): a garment squeezed onto the body
// (its vertices 35 % closer to the body axis, much of it inside) is refined with the vertices
// alone and with the edge midpoints as well; garment edges through the body surface are counted
// by an independent segment–triangle test (sim::count_edges_through). With vertices alone
// shoulder tips and the bust pass between the vertices; the midpoints take those edges out.
TEST(Refiner, EdgeContactPointsTakeGarmentEdgesOutOfTheBody) {
  const body::Body b = body::BodyModel::shipped().build(body::BodyParams{});
  const sim::Garment g = sim::make_garment(pattern_dir() / "tshirt.json", "M", 0.03);
  RowMatrixX3d Y = g.welding.weld(sim::place_garment(g, body::body_shape(b)));
  const Eigen::RowVector3d axis = b.joint("pelvis").transpose();
  for (int i = 0; i < Y.rows(); ++i) {
    Y(i, 0) = axis[0] + 0.65 * (Y(i, 0) - axis[0]);
    Y(i, 2) = axis[2] + 0.65 * (Y(i, 2) - axis[2]);
  }
  const sim::MeshCollider collider(b.skin);
  ASSERT_GT(sim::count_edges_through(TriMesh{Y, g.welded_faces}, collider), 100);
  refine::RefineOptions vertices_only;
  vertices_only.edge_points = false;
  vertices_only.body_points = false;
  const auto r0 = refine::Refiner(g.welded_faces, b.skin.F, vertices_only).refine(b.skin.V, Y);
  refine::RefineOptions no_body_points;
  no_body_points.body_points = false;
  const auto r1 = refine::Refiner(g.welded_faces, b.skin.F, no_body_points).refine(b.skin.V, Y);
  const auto r2 = refine::Refiner(g.welded_faces, b.skin.F).refine(b.skin.V, Y);
  const int e0 = sim::count_edges_through(TriMesh{r0.garment, g.welded_faces}, collider);
  const int e1 = sim::count_edges_through(TriMesh{r1.garment, g.welded_faces}, collider);
  const int e2 = sim::count_edges_through(TriMesh{r2.garment, g.welded_faces}, collider);
  EXPECT_EQ(sim::count_penetrations(r0.garment, collider), 0) << "r0";
  EXPECT_EQ(sim::count_penetrations(r1.garment, collider), 0) << "r1";
  EXPECT_EQ(sim::count_penetrations(r2.garment, collider), 0) << "r2";
  EXPECT_GT(e0, 0);
  EXPECT_LE(e1, e0 / 5) << "edges through: vertices only " << e0 << ", with edge points " << e1;
  // Body points (RefineOptions::body_points) leave almost no body vertex under-cleared (under a
  // face less than the clearance above it), and they take over half of the remaining edges out; what
  // is left here are 7-15 cm edges of this squeezed mesh slicing through the shoulders far from
  // any body vertex (BodyPointsTakeAFeatureOutOfALargeFace: the case they are for).
  EXPECT_GT(r2.body_points_before, 0);
  EXPECT_LE(r2.body_points_after, r2.body_points_before / 50);
  EXPECT_LT(e2, e1 / 2) << "edges through: with edge points " << e1 << ", with body points too " << e2;
  std::printf("edges through the body: vertices only %d, with edge points %d, with body points too %d (%d body vertices under faces before)\n",
              e0, e1, e2, r2.body_points_before);
}

// Body points (RefineOptions::body_points): a body feature under the interior of a large face. A
// 16 cm square sheet of two triangles lies in the tangent plane of the belly's most forward
// point, 1.5 mm into the body there, that point 5.7 cm from the diagonal: every vertex and edge
// midpoint is outside (the belly curves away), but the skin pierces the face. Independent
// count: body edges that cross the sheet (an AABB segment–triangle test on the sheet).
TEST(Refiner, BodyPointsTakeAFeatureOutOfALargeFace) {
  const auto& s = scene();
  const RowMatrixX3d& B = s.body.skin.V;
  const RowMatrixX3d N = vertex_normals(B, s.body.skin.F);
  const double h = B.col(1).maxCoeff();
  int belly = 0;
  for (int i = 0; i < B.rows(); ++i)
    if (std::abs(B(i, 1) - 0.6 * h) < 0.02 && std::abs(B(i, 0)) < 0.05 && B(i, 2) > B(belly, 2)) belly = i;
  const Eigen::Vector3d n = N.row(belly).transpose();
  const Eigen::Vector3d u = n.cross(Eigen::Vector3d::UnitY()).normalized(), v = n.cross(u);
  // Tangent coordinates of the corners; the belly point sits at (4, −4) cm in them.
  const Eigen::Vector3d origin = B.row(belly).transpose() - 0.04 * u + 0.04 * v - 0.0015 * n;
  RowMatrixX3d Y(4, 3);
  const double c[4][2] = {{-0.08, -0.08}, {0.08, -0.08}, {0.08, 0.08}, {-0.08, 0.08}};
  for (int k = 0; k < 4; ++k) Y.row(k) = (origin + c[k][0] * u + c[k][1] * v).transpose();
  RowMatrixX3i F(2, 3);
  F << 0, 1, 2, 0, 2, 3;
  const sim::MeshCollider body(s.body.skin);
  auto body_edges_through = [&](const RowMatrixX3d& X) {
    return sim::count_edges_through(s.body.skin, sim::MeshCollider(TriMesh{X, F}));
  };
  ASSERT_EQ(sim::count_penetrations(Y, body), 0);
  ASSERT_EQ(sim::count_edges_through(TriMesh{Y, F}, body), 0) << "no sheet edge meets the body";
  ASSERT_GT(body_edges_through(Y), 0) << "the skin pierces the face";
  refine::RefineOptions without;
  without.body_points = false;
  const auto r0 = refine::Refiner(F, s.body.skin.F, without).refine(B, Y);
  const auto r1 = refine::Refiner(F, s.body.skin.F).refine(B, Y);
  const int e0 = body_edges_through(r0.garment), e1 = body_edges_through(r1.garment);
  std::printf("body edges through the sheet: %d before, %d refined without body points, %d with (%d body vertices under-cleared before)\n",
              body_edges_through(Y), e0, e1, r1.body_points_before);
  EXPECT_GT(e0, 0) << "vertices and edge points alone leave the skin through the face";
  EXPECT_GT(r1.body_points_before, 0);
  EXPECT_EQ(r1.body_points_after, 0);
  EXPECT_EQ(e1, 0);
  EXPECT_EQ(sim::count_penetrations(r1.garment, body), 0);
  // The clearance along each body vertex's normal under the face: at least ε (less rounding).
  for (int i = 0; i < B.rows(); ++i) {
    const Eigen::Vector3d p = B.row(i).transpose(), nb = N.row(i).transpose();
    for (int f = 0; f < 2; ++f) {
      const Eigen::Vector3d a = r1.garment.row(F(f, 0)), b = r1.garment.row(F(f, 1)), cc = r1.garment.row(F(f, 2));
      const Eigen::Vector3d nt = (b - a).cross(cc - a).normalized();
      if (std::abs(nb.dot(nt)) < 0.5) continue;
      const double t = (a - p).dot(nt) / nb.dot(nt);
      const Eigen::Vector3d x = p + t * nb;
      // Inside the face (same-side tests on its three edges).
      const bool in = (b - a).cross(x - a).dot(nt) >= 0 && (cc - b).cross(x - b).dot(nt) >= 0 && (a - cc).cross(x - cc).dot(nt) >= 0;
      if (in && std::abs(t) < 0.01) {
        EXPECT_GT(t, without.point_clearance - 1e-6) << "body vertex " << i << " face " << f;
      }
    }
  }
}

// The final projection pushes along the interpolated body normal, which leaves the distance's
// gradient by an angle θ; pushed by the deficit alone, a point comes out short by (1 − cos θ) of
// it and needs another round, then another (measured on the dress S on a large body: 5–6 rounds,
// 80–110 points pushed again by under 0.1 mm in each). Scaled by 1 / cos θ, one push clears it.
// Scene: a 12-sided tube of radius 10 cm as the body (its faces' normals up to 15° from the
// interpolated ones), a 48-sided tube of radius 9.5 cm inside it as the garment, no solves
// (iterations 0: the projection alone). Independent check: each garment vertex's distance to the
// body's faces by the collider's exact closest point, at least ε (and within 1 mm of it: a
// vertex also takes the push of its edges' midpoints, which lie deeper, on the chord).
TEST(Refiner, TheFinalProjectionClearsAPointInOnePush) {
  auto tube = [](double radius, int sides, double y0, double y1, int rings) {
    TriMesh m;
    m.V.resize(sides * rings, 3);
    m.F.resize(2 * sides * (rings - 1), 3);
    for (int r = 0; r < rings; ++r)
      for (int k = 0; k < sides; ++k) {
        const double a = 2 * M_PI * k / sides;
        m.V.row(r * sides + k) << radius * std::cos(a), y0 + (y1 - y0) * r / (rings - 1), radius * std::sin(a);
      }
    int f = 0;
    for (int r = 0; r + 1 < rings; ++r)
      for (int k = 0; k < sides; ++k) {
        const int a = r * sides + k, b = r * sides + (k + 1) % sides, c = a + sides, d = b + sides;
        m.F.row(f++) << a, c, b;  // outward normals
        m.F.row(f++) << b, c, d;
      }
    return m;
  };
  const TriMesh body = tube(0.10, 12, 0.0, 0.4, 9);
  const TriMesh garment = tube(0.095, 48, 0.15, 0.25, 6);
  refine::RefineOptions o;
  o.iterations = 0;
  const auto r = refine::Refiner(garment.F, body.F, o).refine(body.V, garment.V);
  EXPECT_GT(r.close_points_before, 200);
  EXPECT_EQ(r.close_points_after, 0);
  EXPECT_EQ(r.projection_rounds, 1) << r.projected << " vertex pushes";
  const sim::MeshCollider collider(body);
  double lo = 1, hi = 0;
  for (int i = 0; i < r.garment.rows(); ++i) {
    sim::Contact c;
    ASSERT_TRUE(sim::nearest_contact({&collider}, r.garment.row(i).transpose(), 1.0, c));
    lo = std::min(lo, c.distance);
    hi = std::max(hi, c.distance);
  }
  EXPECT_GE(lo, o.clearance - 1e-9);
  EXPECT_LE(hi, o.clearance + 1e-3);
  std::printf("projection: %d round(s), %d vertex pushes; vertices %.4f-%.4f mm from the body\n", r.projection_rounds, r.projected, 1e3 * lo,
              1e3 * hi);
}

// Body points on a face whose middle is farther from its corners than half its longest edge: an
// equilateral 20 cm face (its centroid 11.5 cm from each corner) 1 mm above the tip of a thin
// spike, every corner 11.4 cm or more from the spike. Culling faces by half the longest edge
// (10 cm, plus clearance and depth: 10.8 cm) left it unsearched and the tip 1 mm under the cloth;
// by longest / √3 the tip is found and the face lifted to the clearance above it.
TEST(Refiner, BodyPointsUnderTheMiddleOfAnEquilateralFace) {
  TriMesh spike;
  spike.V.resize(4, 3);
  spike.V << 0, 0, -0.001, 0.01, 0, -0.1, -0.005, 0.00866, -0.1, -0.005, -0.00866, -0.1;
  spike.F.resize(4, 3);
  spike.F << 0, 1, 2, 0, 2, 3, 0, 3, 1, 1, 3, 2;  // outward
  ASSERT_GT(vertex_normals(spike.V, spike.F)(0, 2), 0.99) << "the tip's normal points at the face";
  const double L = 0.2, R = L / std::sqrt(3.0);
  RowMatrixX3d Y(3, 3);
  for (int k = 0; k < 3; ++k) Y.row(k) << R * std::cos(2 * M_PI * k / 3), R * std::sin(2 * M_PI * k / 3), 0;
  RowMatrixX3i F(1, 3);
  F << 0, 1, 2;
  const refine::RefineOptions o;
  const sim::MeshCollider collider(spike);
  for (int k = 0; k < 3; ++k) {
    sim::Contact c;
    ASSERT_TRUE(sim::nearest_contact({&collider}, Y.row(k).transpose(), 1.0, c));
    ASSERT_GT(c.distance, 0.5 * L + o.point_clearance + 0.005) << "half the longest edge would cull the face";
  }
  const auto r = refine::Refiner(F, spike.F).refine(spike.V, Y);
  EXPECT_GT(r.body_points_before, 0);
  EXPECT_EQ(r.body_points_after, 0);
  // The tip's clearance under the refined face, along its normal (+z).
  const Eigen::Vector3d a = r.garment.row(0), b = r.garment.row(1), c = r.garment.row(2);
  const Eigen::Vector3d nt = (b - a).cross(c - a).normalized();
  const Eigen::Vector3d tip = spike.V.row(0).transpose();
  const double height = (a - tip).dot(nt) / nt.z();
  EXPECT_GE(height, o.point_clearance - 1e-9);
}
