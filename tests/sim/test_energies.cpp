#include "vfit/sim/energies.hpp"
#include "vfit/sim/cloth_model.hpp"
#include "vfit/sim/scene.hpp"
#include "vfit/sim/static_equilibrium.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <functional>
#include <random>

using namespace vfit::sim;

namespace {
/// Central-difference gradient of f at x.
Eigen::VectorXd fd_gradient(const std::function<double(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& x,
                            double eps = 1e-6) {
  Eigen::VectorXd g(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    Eigen::VectorXd a = x, b = x;
    a(i) += eps;
    b(i) -= eps;
    g(i) = (f(a) - f(b)) / (2 * eps);
  }
  return g;
}
Eigen::MatrixXd fd_jacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& g, const Eigen::VectorXd& x,
                            double eps = 1e-6) {
  Eigen::MatrixXd J(x.size(), x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    Eigen::VectorXd a = x, b = x;
    a(i) += eps;
    b(i) -= eps;
    J.col(i) = (g(a) - g(b)) / (2 * eps);
  }
  return J;
}
Eigen::VectorXd random_vector(int n, unsigned seed, double scale = 0.05) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::VectorXd v(n);
  for (auto& x : v) x = u(rng);
  return v;
}
}  // namespace

class SpringFd : public ::testing::TestWithParam<std::tuple<double, double, double, double>> {};

TEST_P(SpringFd, GradientAndHessianMatchFiniteDifferences) {
  const auto [k2, limit, compression, jamming] = GetParam();
  const double rest = 0.04, k = 25.0;
  for (unsigned seed = 0; seed < 20; ++seed) {
    Eigen::VectorXd x = random_vector(6, seed);
    x.tail<3>() += Eigen::Vector3d(0.045, 0.0, 0.0);  // stretched or compressed around the rest length
    auto E = [&](const Eigen::VectorXd& y) { return spring_energy(y.head<3>(), y.tail<3>(), rest, k, k2, limit, compression, jamming); };
    auto G = [&](const Eigen::VectorXd& y) -> Eigen::VectorXd {
      return spring_gradient(y.head<3>(), y.tail<3>(), rest, k, k2, limit, compression, jamming);
    };
    const Eigen::VectorXd g = G(x);
    EXPECT_LT((g - fd_gradient(E, x)).norm(), 1e-6 * (1 + g.norm())) << seed;
    const Matrix6d H = spring_hessian(x.head<3>(), x.tail<3>(), rest, k, false, k2, limit, compression, jamming);
    EXPECT_LT((H - fd_jacobian(G, x)).norm(), 1e-4 * (1 + H.norm())) << seed;
    // The projected Hessian is positive semi-definite.
    const Matrix6d P = spring_hessian(x.head<3>(), x.tail<3>(), rest, k, true, k2, limit, compression, jamming);
    EXPECT_GE(Eigen::SelfAdjointEigenSolver<Matrix6d>(P).eigenvalues().minCoeff(), -1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(Laws, SpringFd,
                         ::testing::Values(std::make_tuple(0.0, 0.0, 1.0, 1.0), std::make_tuple(400.0, 0.05, 1.0, 1.0),
                                           std::make_tuple(0.0, 0.0, 0.1, 1.0), std::make_tuple(0.0, 0.0, 0.1, 0.2)),
                         [](const auto& info) {
                           // (stiffening k2, stretch limit, compression ratio, jamming strain)
                           if (std::get<0>(info.param) > 0) return std::string("Stiffening");
                           if (std::get<3>(info.param) < 1) return std::string("JammedCompression");
                           return std::string(std::get<2>(info.param) < 1 ? "SoftCompression" : "Linear");
                         });

TEST(Spring, JammingBringsBackTheTensileStiffnessBeyondItsStrain) {
  // compression c = 0.001, jamming at 20 %: the force is c·k·(l − L) down to l = 0.8·L, and
  // c·k·(l − L) + (1 − c)·k·(l − 0.8·L) below — continuous at 0.8·L, with the tensile k as the
  // axial stiffness beyond (the stepper's bounded Hessian too); jamming 1 is the plain law.
  const double k = 100, L = 0.02, c = 0.001;
  auto force = [&](double strain, double jam) {
    return spring_gradient(Eigen::Vector3d::Zero(), Eigen::Vector3d((1 + strain) * L, 0, 0), L, k, 0, 0, c, jam)(3);
  };
  EXPECT_NEAR(force(0.05, 0.2), k * 0.05 * L, 1e-12);  // tension: unchanged
  for (double strain : {-0.1, -0.2, -0.3, -0.5})
    EXPECT_NEAR(force(strain, 0.2), c * k * strain * L + (strain < -0.2 ? (1 - c) * k * (strain + 0.2) * L : 0.0), 1e-12) << strain;
  EXPECT_NEAR(force(-0.2 - 1e-9, 0.2), force(-0.2 + 1e-9, 0.2), 1e-8);  // no jump (2e-9 m of spring at k)
  EXPECT_NEAR(force(-0.3, 1.0), c * k * -0.3 * L, 1e-12);
  auto axial = [&](double strain, double jam, bool bound) {
    return spring_hessian_block(Eigen::Vector3d::Zero(), Eigen::Vector3d((1 + strain) * L, 0, 0), L, k, true, 0, 0, c, bound, jam)(0, 0);
  };
  EXPECT_NEAR(axial(-0.1, 0.2, false), c * k, 1e-9);
  EXPECT_NEAR(axial(-0.3, 0.2, false), k, 1e-9);
  EXPECT_NEAR(axial(-0.3, 0.2, true), k, 1e-9);
  EXPECT_NEAR(axial(-0.3, 1.0, false), c * k, 1e-9);
  const double e = spring_energy(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.7 * L, 0, 0), L, k, 0, 0, c, 0.2);
  EXPECT_NEAR(e, 0.5 * c * k * 0.09 * L * L + 0.5 * (1 - c) * k * 0.01 * L * L, 1e-15);
}

TEST(SpringFd, ZeroRestLengthStitch) {
  const Eigen::VectorXd x = random_vector(6, 3);
  auto E = [&](const Eigen::VectorXd& y) { return spring_energy(y.head<3>(), y.tail<3>(), 0.0, 80.0); };
  EXPECT_LT((spring_gradient(x.head<3>(), x.tail<3>(), 0.0, 80.0) - fd_gradient(E, x)).norm(), 1e-6);
  EXPECT_NEAR(E(x), 40.0 * (x.head<3>() - x.tail<3>()).squaredNorm(), 1e-12);
}

TEST(Bending, FlatStencilHasZeroEnergyAndDerivativesMatch) {
  // Two triangles sharing the edge (x0, x1), flat in the plane z = 0.
  const Eigen::Vector3d x0(0, 0, 0), x1(0.02, 0.001, 0), x2(0.011, 0.017, 0), x3(0.008, -0.015, 0);
  const Eigen::Vector4d K = bending_weights(x0, x1, x2, x3, 2e-5);
  Eigen::Matrix<double, 4, 3> X;
  X << x0.transpose(), x1.transpose(), x2.transpose(), x3.transpose();
  EXPECT_LT((K.transpose() * X).norm(), 1e-12);  // the discrete Laplacian of a plane vanishes
  EXPECT_NEAR(bending_energy(X, K), 0.0, 1e-20);
  // Any rigid motion keeps it zero; folding the hinge raises it.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  Eigen::Matrix<double, 4, 3> Y = (X * R.transpose()).rowwise() + Eigen::RowVector3d(0.1, -0.2, 0.3);
  EXPECT_NEAR(bending_energy(Y, K), 0.0, 1e-18);
  Eigen::Matrix<double, 4, 3> folded = X;
  folded(2, 2) = 0.005;
  EXPECT_GT(bending_energy(folded, K), 1e-9);
  const Eigen::VectorXd x = Eigen::Map<const Eigen::Matrix<double, 12, 1>>(Eigen::Matrix<double, 4, 3, Eigen::RowMajor>(folded).data());
  auto unflat = [](const Eigen::VectorXd& v) {
    Eigen::Matrix<double, 4, 3, Eigen::RowMajor> M = Eigen::Map<const Eigen::Matrix<double, 4, 3, Eigen::RowMajor>>(v.data());
    return Eigen::Matrix<double, 4, 3>(M);
  };
  auto E = [&](const Eigen::VectorXd& v) { return bending_energy(unflat(v), K); };
  auto G = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd { return bending_gradient(unflat(v), K); };
  EXPECT_LT((G(x) - fd_gradient(E, x, 1e-7)).norm(), 1e-6 * (1 + G(x).norm()));
  EXPECT_LT((Eigen::MatrixXd(bending_hessian(K)) - fd_jacobian(G, x)).norm(), 1e-5 * (1 + bending_hessian(K).norm()));
}

TEST(Contact, PenaltyDerivativesMatchAndVanishOutside) {
  const Eigen::Vector3d n = Eigen::Vector3d(0.2, 1, -0.1).normalized(), c(0.1, 0.5, 0);
  const double t = 0.003, k = 500;
  // Depths 2 mm (beyond the ramp), 0.4 mm (on the cubic ramp), for the plain and the C² penalty.
  for (double depth : {0.002, 0.0004})
    for (double w : {0.0, 0.001}) {
      const Eigen::Vector3d inside = c + (t - depth) * n + Eigen::Vector3d(0.01, 0, 0.02).cross(n);
      auto E = [&](const Eigen::VectorXd& y) { return contact_energy(y, n, c, t, k, w); };
      const Eigen::VectorXd x = inside;
      EXPECT_LT((contact_gradient(inside, n, c, t, k, w) - fd_gradient(E, x)).norm(), 1e-8 + 1e-5 * contact_force(depth, k, w)) << depth << " " << w;
      auto G = [&](const Eigen::VectorXd& y) -> Eigen::VectorXd { return contact_gradient(y, n, c, t, k, w); };
      EXPECT_LT((Eigen::MatrixXd(contact_hessian(inside, n, c, t, k, w)) - fd_jacobian(G, x)).norm(), 1e-5) << depth << " " << w;
      EXPECT_NEAR(contact_force(depth, k, w), contact_gradient(inside, n, c, t, k, w).norm(), 1e-12);
      EXPECT_EQ(contact_energy(c + 0.01 * n, n, c, t, k, w), 0.0);
      EXPECT_EQ(contact_gradient(c + 0.01 * n, n, c, t, k, w).norm(), 0.0);
    }
  // C²: the stiffness is continuous where the ramp starts and where it ends.
  const double w = 0.001;
  EXPECT_NEAR(contact_hessian(c + (t - 1e-9) * n, n, c, t, k, w).norm(), 0.0, 1e-3 * k);
  EXPECT_NEAR(contact_hessian(c + (t - w + 1e-9) * n, n, c, t, k, w).norm(),
              contact_hessian(c + (t - w - 1e-9) * n, n, c, t, k, w).norm(), 1e-3 * k);
  // Beyond the ramp the force is the plain penalty's, less k·w/2.
  EXPECT_NEAR(contact_force(0.002, k, w), k * (0.002 - w / 2), 1e-12);
}

// Self-contact (energies.hpp): a vertex 0.5 mm above a triangle (coefficients (1, −w)) and two
// crossing edges 0.8 mm apart (coefficients (1 − s, s, −(1 − t), −t)), 2 mm thickness: gradient and
// Hessian against finite differences, the force split by the coefficients (Σ c_k f_k = the
// separation's force, momentum conserved: the forces sum to zero), and nothing beyond the band.
TEST(SelfContactEnergy, DerivativesMatchAndConserveMomentum) {
  const double t = 0.002, k = 300;
  const Eigen::Vector3d n = Eigen::Vector3d(0.1, 1, 0.2).normalized();
  struct Case {
    Eigen::Matrix<double, 4, 3> X;
    Eigen::Vector4d c;
  };
  std::vector<Case> cases(2);
  // Vertex over the triangle's point q = 0.2 a + 0.5 b + 0.3 c.
  cases[0].X << 0, 0, 0, 0.05, 0, 0, 0, 0, 0.05, 0, 0, 0;
  const Eigen::Vector3d w(0.2, 0.5, 0.3);
  const Eigen::Vector3d q = (w.transpose() * cases[0].X.bottomRows(3)).transpose();
  cases[0].X.row(0) = (q + 0.0005 * n).transpose();
  cases[0].c << 1, -w(0), -w(1), -w(2);
  // Edge (a0, a1) 0.8 mm above the edge (b0, b1), closest at s = 0.4, t = 0.6.
  const Eigen::Vector3d b0(0, 0, 0), b1(0.04, 0, 0.0), dir = Eigen::Vector3d(0, 0, 1);
  const Eigen::Vector3d pb = b0 + 0.6 * (b1 - b0), pa = pb + 0.0008 * Eigen::Vector3d::UnitY();
  cases[1].X.row(0) = (pa - 0.4 * 0.05 * dir).transpose();
  cases[1].X.row(1) = (pa + 0.6 * 0.05 * dir).transpose();
  cases[1].X.row(2) = b0.transpose();
  cases[1].X.row(3) = b1.transpose();
  cases[1].c << 0.6, 0.4, -0.4, -0.6;
  const Eigen::Vector3d n1 = Eigen::Vector3d::UnitY();
  for (int ci = 0; ci < 2; ++ci) {
    const Case& cs = cases[ci];
    const Eigen::Vector3d nn = ci == 0 ? n : n1;
    auto unflat = [](const Eigen::VectorXd& v) {
      Eigen::Matrix<double, 4, 3, Eigen::RowMajor> M = Eigen::Map<const Eigen::Matrix<double, 4, 3, Eigen::RowMajor>>(v.data());
      return Eigen::Matrix<double, 4, 3>(M);
    };
    Eigen::Matrix<double, 4, 3, Eigen::RowMajor> Xr = cs.X;
    const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(Xr.data(), 12);
    auto E = [&](const Eigen::VectorXd& v) { return self_contact_energy(unflat(v), cs.c, nn, t, k); };
    auto G = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd { return self_contact_gradient(unflat(v), cs.c, nn, t, k); };
    const Eigen::VectorXd g = G(x);
    EXPECT_GT(E(x), 0.0) << ci;
    EXPECT_LT((g - fd_gradient(E, x, 1e-8)).norm(), 1e-6 * (1 + g.norm())) << ci;
    EXPECT_LT((Eigen::MatrixXd(self_contact_hessian(cs.X, cs.c, nn, t, k)) - fd_jacobian(G, x)).norm(), 1e-5 * k) << ci;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int a = 0; a < 4; ++a) sum += g.segment<3>(3 * a);
    EXPECT_LT(sum.norm(), 1e-12 * (1 + g.norm())) << ci;
    const double depth = ci == 0 ? t - 0.0005 : t - 0.0008;
    EXPECT_NEAR(g.head<3>().norm() / std::abs(cs.c(0)), k * depth, 1e-9) << ci;
    // Beyond the thickness: nothing.
    Eigen::Matrix<double, 4, 3> far = cs.X;
    far.row(0) += 0.01 * nn.transpose();
    if (ci == 1) far.row(1) += 0.01 * nn.transpose();
    EXPECT_EQ(self_contact_energy(far, cs.c, nn, t, k), 0.0) << ci;
  }
}

namespace {
// The relaxed cylinder's share of the sampled one's energy that bending_calibration assumes.
constexpr double kRelaxed = 0.935;

// The bending energy of `X` summed over the stencils whose four vertices pass `keep`.
double bending_sum(const ClothModel& m, const vfit::RowMatrixX3d& X, const std::function<bool(int)>& keep = {}) {
  double E = 0;
  for (const auto& b : m.bends) {
    bool in = true;
    for (int a = 0; a < 4 && keep; ++a) in = in && keep(b.v[a]);
    if (!in) continue;
    Eigen::Matrix<double, 4, 3> P;
    for (int a = 0; a < 4; ++a) P.row(a) = X.row(b.v[a]);
    E += bending_energy(P, b.K);
  }
  return E;
}

// The model with each stencil back at the (A0 + A1)/3 of bending_weights (no border's share).
ClothModel bare_of(ClothModel m) {
  for (auto& b : m.bends) b.K /= std::sqrt(b.area_share);
  return m;
}

// Sheet lying in x–z, rolled onto a cylinder of radius R (up +y) whose circumference runs along
// the in-plane direction at `turn` from x: the vertices placed on it, the sheet unstretched.
vfit::RowMatrixX3d rolled(const vfit::RowMatrixX3d& V, double R, double turn) {
  vfit::RowMatrixX3d X = V;
  const double c = std::cos(turn), s = std::sin(turn);
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    const double u = c * V(i, 0) + s * V(i, 2), w = -s * V(i, 0) + c * V(i, 2), xu = R * std::sin(u / R);
    X.row(i) << c * xu - s * w, R * (1 - std::cos(u / R)), s * xu + c * w;
  }
  return X;
}
}  // namespace

TEST(Bending, SheetBentToACylinderStoresHalfBKappaSquaredPerArea) {
  // B is the bending rigidity in N·m: a 60 × 60 cm sheet (CGAL meshing, 2 cm edges) with its
  // vertices placed on a cylinder of radius R, about either material axis, stores ½·B·A/R² over
  // the relaxed share (kRelaxed, the next test): within 5 % (the triangulation's own variation
  // with the axis). Its border's triangles count in full (cover_faces_with_bending).
  vfit::RowMatrixX3d V, rest;
  vfit::RowMatrixX3i F;
  make_rectangle(0.6, 0.6, 0.02, V, F);
  rest = vfit::RowMatrixX3d::Zero(V.rows(), 3);
  rest.col(0) = V.col(0);
  rest.col(1) = V.col(2);
  Fabric fab;
  fab.bending = 2e-5;
  const ClothModel m = make_cloth_model(rest, F, grain_field(rest, F, Eigen::Vector3d::UnitY()), fab);
  for (int axis : {0, 1})
    for (double R : {0.1, 0.25}) {
      vfit::RowMatrixX3d X(rest.rows(), 3);
      for (Eigen::Index i = 0; i < rest.rows(); ++i) {
        const double u = rest(i, axis), w = rest(i, 1 - axis), th = u / R;
        X.row(i) << R * std::sin(th), w, R * (1 - std::cos(th));
      }
      EXPECT_NEAR(bending_sum(m, X) / (0.5 * fab.bending * 0.36 / (R * R)) * kRelaxed, 1.0, 0.05) << "axis " << axis << ", R " << R;
    }
}

TEST(Bending, ACylinderRelaxedWithItsBorderHeldStoresHalfBKappaSquared) {
  // The calibration itself (energies.hpp): an 8 cm sheet of 4 mm edges rolled onto a 10 cm
  // cylinder, its border (two edges wide) held there and the inside solved to equilibrium,
  // stores ½·B·A/R² inside (within 4 %, the mean over four axis directions 45° apart). The
  // inside moves by micrometres from the sampled cylinder and sheds about 6 % of its energy:
  // the stencils' own slack, which the calibration takes into account. The uncalibrated (3.45)
  // energy of the earlier versions fails this test (0.935 of it).
  vfit::RowMatrixX3d V;
  vfit::RowMatrixX3i F;
  const double W = 0.08, e = 0.004, R = 0.1;
  make_rectangle(W, W, e, V, F);
  Fabric fab;
  fab.bending = 1.5e-5;
  fab.density = 0.187;
  fab.stretch_warp = 140;
  fab.stretch_weft = 90;
  fab.shear = 30;
  const ClothModel m = make_cloth_model(V, F, grain_field(V, F, Eigen::Vector3d::UnitX()), fab);
  auto within = [&](int i, double margin) { return std::abs(V(i, 0)) < W / 2 - margin && std::abs(V(i, 2)) < W / 2 - margin; };
  auto inside = [&](int i) { return within(i, 4 * e); };
  const Eigen::VectorXd face_area = vfit::face_areas(V, F);
  double area = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (inside(F(f, 0)) && inside(F(f, 1)) && inside(F(f, 2))) area += face_area[f];
  ASSERT_GT(area, 0.3 * W * W);
  StaticOptions so;
  so.gravity = Eigen::Vector3d(0, -1e-6, 0);  // weightless, but with a weight for the residual's scale
  so.tolerance = 1e-3;
  so.max_iterations = 60;
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    if (!within(static_cast<int>(i), 2 * e)) so.pinned.push_back(static_cast<int>(i));
  double sampled = 0, relaxed = 0;
  for (double turn : {0.0, 45.0, 90.0, 135.0}) {
    const vfit::RowMatrixX3d X0 = rolled(V, R, turn * M_PI / 180);
    vfit::RowMatrixX3d X = X0;
    static_equilibrium(m, X, {}, so);
    EXPECT_LT((X - X0).rowwise().norm().maxCoeff(), 5e-4) << turn;  // it stays on the cylinder
    sampled += bending_sum(m, X0, inside) / 4;
    relaxed += bending_sum(m, X, inside) / 4;
  }
  const double expected = 0.5 * fab.bending * area / (R * R);
  EXPECT_NEAR(relaxed / expected, 1.0, 0.04);
  EXPECT_GT(relaxed / sampled, 0.90);
  EXPECT_LT(relaxed / sampled, 0.97);
}

TEST(Bending, TheStencilsCoverTheTrianglesOfTheClothsBorder) {
  // A 25 × 60 mm strip of 4 mm edges (BS 3356's width) rolled along its length: without the
  // border's share (cover_faces_with_bending) its stencils stand for 95.5 % of its area and it
  // stores 4 % less (measured); with it, the whole strip stores ½·B·A/R² (over kRelaxed, within
  // 4 %), as a wide sheet does. And the share is idempotent.
  vfit::RowMatrixX3d V;
  vfit::RowMatrixX3i F;
  make_rectangle(0.06, 0.025, 0.004, V, F);
  Fabric fab;
  fab.bending = 2e-5;
  ClothModel m = make_cloth_model(V, F, grain_field(V, F, Eigen::Vector3d::UnitX()), fab);
  const double R = 0.1, expected = 0.5 * fab.bending * 0.06 * 0.025 / (R * R) / kRelaxed;
  const vfit::RowMatrixX3d X = rolled(V, R, 0);
  const double covered = bending_sum(m, X);
  EXPECT_NEAR(covered / expected, 1.0, 0.04);
  EXPECT_LT(bending_sum(bare_of(m), X), 0.97 * covered);
  const Eigen::VectorXd area = vfit::face_areas(V, F);
  cover_faces_with_bending(m, area);
  EXPECT_NEAR(bending_sum(m, X), covered, 1e-12 * covered);
  // Each stencil's share: A0/n0 + A1/n1, summing to the area of every face with a stencil.
  double shares = 0;
  for (const auto& b : m.bends) {
    Eigen::Matrix<double, 4, 3> P;
    for (int a = 0; a < 4; ++a) P.row(a) = V.row(b.v[a]);
    const double A0 = 0.5 * (P.row(1) - P.row(0)).cross(P.row(2) - P.row(0)).norm(),
                 A1 = 0.5 * (P.row(1) - P.row(0)).cross(P.row(3) - P.row(0)).norm();
    shares += b.area_share * (A0 + A1) / 3;
  }
  EXPECT_NEAR(shares, area.sum(), 1e-9 * area.sum());
}

TEST(Bending, DoublyCurvedSheetsFollowTheEdgeStencilsPlateLaw) {
  // The quadratic bending sums, per interior edge, the square of its 4-point stencil Σ K_i x_i,
  // which on a small bend y = ½(κ1 u² + κ2 w²) measures 3κ_n − κ_t (κ_n across the edge, κ_t
  // along it: the stencil's opposite vertices sit √3/2 of an edge off it, its own vertices ½ an
  // edge along it). Averaged over an isotropic meshing's edge directions that is
  // 3κ1² + 3κ2² − 2κ1κ2: relative to the cylinder (κ2 = 0), E/E_cyl = 1 + r² − 2r/3 with
  // r = κ2/κ1 — a plate whose Poisson's ratio is −1/3, so a dome costs 4/3 of the cylinder and a
  // saddle 8/3 (∫H² would give 4 and 0). Bergou et al. build it for inextensible (isometric)
  // bending, where κ1·κ2 = 0, so only the cylinder's calibration matters for cloth that does not
  // stretch. The same in any in-plane orientation of the principal directions, to the meshing's
  // own variation.
  vfit::RowMatrixX3d V;
  vfit::RowMatrixX3i F;
  make_rectangle(0.3, 0.3, 0.004, V, F);
  Fabric fab;
  fab.bending = 2e-5;
  const ClothModel m = make_cloth_model(V, F, grain_field(V, F, Eigen::Vector3d::UnitX()), fab);
  auto energy = [&](double k1, double k2, double turn) {
    vfit::RowMatrixX3d X = V;
    const double c = std::cos(turn), s = std::sin(turn);
    for (Eigen::Index i = 0; i < V.rows(); ++i) {
      const double u = c * V(i, 0) + s * V(i, 2), w = -s * V(i, 0) + c * V(i, 2);
      X(i, 1) = 0.5 * (k1 * u * u + k2 * w * w);
    }
    return bending_sum(m, X);
  };
  const double k1 = 5.0, cylinder = energy(k1, 0, 0);  // 1/m: slopes under 0.75 at the border
  EXPECT_NEAR(cylinder / (0.5 * fab.bending * 0.09 * k1 * k1) * kRelaxed, 1.0, 0.05);  // the calibration
  for (double turn : {0.0, 30 * M_PI / 180, 45 * M_PI / 180})
    for (double r : {-1.0, -0.5, 0.0, 0.5, 1.0})
      // within 8 %: a Delaunay meshing's stencils are not all equilateral (measured: the saddle
      // 2.50–2.73 against 2.67); ∫H² or a hinge-angle energy (dome 8/3, saddle 4/3) are far off
      EXPECT_NEAR(energy(k1, r * k1, turn) / cylinder, 1 + r * r - 2 * r / 3, 0.08 * (1 + r * r - 2 * r / 3))
          << "r " << r << ", turned " << turn;
}

// The stepper's spring Hessian with a soft compression (bound_compression): along the spring
// it keeps the tensile k at the rest length, blends down (continuously) to the true
// compression·k at compression_bound_strain, and is the true one beyond; the force is the
// true law throughout. Without the bound, a released sheet of the knit (compression 0.001)
// gains energy in one step (ClothSim.EnergyDoesNotIncreaseUnderDampingWithoutExternalForces).
TEST(SpringHessian, BoundedCompressionIsAnUpperBoundNearTheRestLength) {
  const double k = 100, rest = 0.02, c = 0.001;
  auto axial = [&](double strain, bool bound) {
    const Eigen::Vector3d a(0, 0, 0), b((1 + strain) * rest, 0, 0);
    return spring_hessian_block(a, b, rest, k, true, 0, 0, c, bound)(0, 0);
  };
  EXPECT_NEAR(axial(-1e-9, true), k, 1e-3);
  EXPECT_NEAR(axial(-1e-9, false), c * k, 1e-9);
  EXPECT_NEAR(axial(-compression_bound_strain, true), c * k, 1e-9);
  EXPECT_NEAR(axial(-2 * compression_bound_strain, true), c * k, 1e-9);
  EXPECT_NEAR(axial(0.01, true), k, 1e-9);  // tension: unchanged
  double previous = axial(-1e-9, true);
  for (int i = 1; i <= 30; ++i) {
    const double s = -compression_bound_strain * i / 30.0, v = axial(s, true);
    EXPECT_LE(v, previous + 1e-12) << s;    // falls monotonically…
    EXPECT_GE(v, axial(s, false) - 1e-12);  // …staying above the true stiffness
    EXPECT_LT(previous - v, 0.1 * k) << s;  // continuously (a step of at most a tenth of k per 0.1 % strain)
    previous = v;
  }
  // The force stays the true compressive law c·k·(l − L).
  const Eigen::Vector3d a(0, 0, 0), b(0.99 * rest, 0, 0);
  EXPECT_NEAR(spring_gradient(a, b, rest, k, 0, 0, c).head<3>().norm(), c * k * 0.01 * rest, 1e-15);
}
