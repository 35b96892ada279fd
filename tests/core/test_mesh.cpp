#include "vfit/core/error.hpp"
#include "vfit/core/mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace vfit;

namespace {
// A unit cube, outward-facing triangles.
TriMesh cube() {
  TriMesh m;
  m.V.resize(8, 3);
  for (int i = 0; i < 8; ++i) m.V.row(i) << (i & 1), (i >> 1) & 1, (i >> 2) & 1;
  m.F.resize(12, 3);
  m.F << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5;
  return m;
}
}  // namespace

TEST(Mesh, CubeAreaEdgesAndClosedBoundary) {
  const TriMesh m = cube();
  EXPECT_NEAR(surface_area(m.V, m.F), 6.0, 1e-12);
  EXPECT_EQ(unique_edges(m.F).rows(), 18);  // 12 cube edges + 6 face diagonals
  EXPECT_EQ(boundary_edges(m.F).rows(), 0);
}

TEST(Mesh, NormalsPointOutwardOnCube) {
  const TriMesh m = cube();
  const RowMatrixX3d N = vertex_normals(m.V, m.F);
  const Eigen::RowVector3d c(0.5, 0.5, 0.5);
  for (int i = 0; i < 8; ++i) EXPECT_GT(N.row(i).dot(m.V.row(i) - c), 0.5);
  const RowMatrixX3d FN = face_normals(m.V, m.F);
  for (int f = 0; f < 12; ++f) EXPECT_NEAR(FN.row(f).norm(), 1.0, 1e-12);
}

TEST(Mesh, OpenSquareHasFourBoundaryEdgesAndAdjacency) {
  TriMesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 0, 2, 3;
  EXPECT_EQ(boundary_edges(m.F).rows(), 4);
  const auto adj = vertex_adjacency(m.F, 4);
  EXPECT_EQ(adj[0].size(), 3u);
  EXPECT_EQ(adj[1].size(), 2u);
}

TEST(Mesh, TriangulateQuadsKeepsArea) {
  Eigen::Matrix<int, Eigen::Dynamic, 4, Eigen::RowMajor> Q(1, 4);
  Q << 0, 1, 2, 3;
  RowMatrixX3d V(4, 3);
  V << 0, 0, 0, 2, 0, 0, 2, 1, 0, 0, 1, 0;
  const RowMatrixX3i F = triangulate_quads(Q);
  ASSERT_EQ(F.rows(), 2);
  EXPECT_NEAR(surface_area(V, F), 2.0, 1e-12);
  EXPECT_GT(face_normals(V, F)(0, 2), 0);
  EXPECT_GT(face_normals(V, F)(1, 2), 0);
}

TEST(Mesh, CheckMeshRejectsNaNAndBadIndices) {
  TriMesh m = cube();
  m.V(3, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(check_mesh(m, "cube"), InputError);
  m = cube();
  m.F(0, 0) = 99;
  try {
    check_mesh(m, "cube");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cube"), std::string::npos);
  }
}

TEST(Mesh, RemoveUnreferencedCompacts) {
  TriMesh m = cube();
  m.V.conservativeResize(9, 3);
  m.V.row(8) << 5, 5, 5;
  const auto [out, map] = remove_unreferenced(m);
  EXPECT_EQ(out.num_vertices(), 8);
  EXPECT_EQ(map[8], -1);
}
