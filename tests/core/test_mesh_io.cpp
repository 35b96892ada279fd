#include "vfit/core/error.hpp"
#include "vfit/core/mesh_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

using namespace vfit;
namespace fs = std::filesystem;

namespace {
fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("vfit_test_io_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

// A bumpy grid with a random vertex order, so that order restoration is really exercised.
TriMesh grid(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.01, 0.01);
  std::vector<int> perm(n * n);
  for (int i = 0; i < n * n; ++i) perm[i] = i;
  std::shuffle(perm.begin(), perm.end(), rng);
  TriMesh m;
  m.V.resize(n * n, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) m.V.row(perm[i * n + j]) << 0.1 * i, 0.1 * j + u(rng), u(rng);
  m.F.resize(2 * (n - 1) * (n - 1), 3);
  int f = 0;
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      const int a = perm[i * n + j], b = perm[(i + 1) * n + j], c = perm[(i + 1) * n + j + 1], d = perm[i * n + j + 1];
      m.F.row(f++) << a, b, c;
      m.F.row(f++) << a, c, d;
    }
  return m;
}
}  // namespace

class MeshIoFormat : public ::testing::TestWithParam<std::string> {};

TEST_P(MeshIoFormat, RoundTripRestoresVertexOrderWithReferenceTopology) {
  const TriMesh m = grid(7, 3);
  const fs::path file = temp_dir() / ("grid" + GetParam());
  write_mesh(file, m);
  ASSERT_TRUE(fs::exists(file));
  const TriMesh raw = read_mesh(file);
  EXPECT_EQ(raw.num_faces(), m.num_faces());
  const TriMesh back = read_mesh_like(file, m.F, m.num_vertices(), "the grid");
  ASSERT_EQ(back.num_vertices(), m.num_vertices());
  EXPECT_LT((back.V - m.V).cwiseAbs().maxCoeff(), 1e-6);  // assimp stores float
  EXPECT_EQ(back.F, m.F);
  // Nothing but the file itself is left in the folder (no temp files, no .mtl).
  for (const auto& e : fs::directory_iterator(file.parent_path()))
    EXPECT_EQ(e.path().filename().string().rfind(".tmp-", 0), std::string::npos) << e.path();
}

INSTANTIATE_TEST_SUITE_P(Formats, MeshIoFormat, ::testing::Values(".obj", ".ply", ".glb"));

TEST(MeshIo, WrongTopologyIsRejectedNamingTheFile) {
  const TriMesh m = grid(6, 1);
  TriMesh other = m;
  other.F.conservativeResize(m.F.rows() - 2, 3);
  const fs::path file = temp_dir() / "short.obj";
  write_mesh(file, other);
  try {
    read_mesh_like(file, m.F, m.num_vertices(), "the grid");
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("short.obj"), std::string::npos);
    EXPECT_NE(what.find("wrong topology"), std::string::npos);
  }
  // Same face count, different connectivity.
  TriMesh flipped = m;
  std::swap(flipped.F(0, 0), flipped.F(5, 2));
  const fs::path f2 = temp_dir() / "scrambled.ply";
  write_mesh(f2, flipped);
  EXPECT_THROW(read_mesh_like(f2, m.F, m.num_vertices(), "the grid"), InputError);
}

TEST(MeshIo, MalformedAndMissingFilesGiveClearErrors) {
  const fs::path bad = temp_dir() / "bad.obj";
  std::ofstream(bad) << "this is not an obj\nf 1 2 x\n";
  try {
    read_mesh(bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.obj"), std::string::npos);
  }
  EXPECT_THROW(read_mesh(temp_dir() / "missing.obj"), InputError);
  EXPECT_THROW(read_mesh(temp_dir() / "mesh.stl"), InputError);
}

TEST(MeshIo, NonFiniteMeshIsNotWritten) {
  TriMesh m = grid(4, 2);
  m.V(2, 0) = std::numeric_limits<double>::infinity();
  const fs::path file = temp_dir() / "nan.obj";
  fs::remove(file);
  EXPECT_THROW(write_mesh(file, m), InputError);
  EXPECT_FALSE(fs::exists(file));
}
