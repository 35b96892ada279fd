#include "vfit/core/atomic_file.hpp"
#include "vfit/core/error.hpp"
#include "vfit/core/npy.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

using namespace vfit;
namespace fs = std::filesystem;

namespace {
fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("vfit_test_npy_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}
}  // namespace

TEST(Npy, Float64AndInt32RoundTripWithShape) {
  const fs::path d = temp_dir();
  std::vector<double> x(2 * 3 * 3);
  for (size_t i = 0; i < x.size(); ++i) x[i] = 0.1 * static_cast<double>(i) - 0.7;
  write_npy(d / "x.npy", x.data(), {2, 3, 3});
  const auto a = read_npy_f64(d / "x.npy");
  EXPECT_EQ(a.shape, (std::vector<std::size_t>{2, 3, 3}));
  EXPECT_EQ(a.data, x);
  std::vector<int> f = {0, 1, 2, 2, 1, 3};
  write_npy(d / "f.npy", f.data(), {2, 3});
  const auto b = read_npy_i32(d / "f.npy");
  EXPECT_EQ(b.shape, (std::vector<std::size_t>{2, 3}));
  EXPECT_EQ(b.data, f);
  // The header is the NumPy one: magic, version 1.0, a dict naming dtype, order and shape.
  const std::string raw = read_text(d / "x.npy");
  EXPECT_EQ(raw.substr(0, 6), "\x93NUMPY");
  EXPECT_NE(raw.find("'descr': '<f8'"), std::string::npos);
  EXPECT_NE(raw.find("'fortran_order': False"), std::string::npos);
  EXPECT_NE(raw.find("(2, 3, 3)"), std::string::npos);
  fs::remove_all(d);
}

TEST(Npy, TruncatedForeignAndWrongDtypeFilesAreRejectedNamingTheFile) {
  const fs::path d = temp_dir();
  std::vector<double> x(30, 1.5);
  write_npy(d / "x.npy", x.data(), {10, 3});
  const std::string raw = read_text(d / "x.npy");
  write_text_atomic(d / "cut.npy", raw.substr(0, raw.size() - 16));
  write_text_atomic(d / "foreign.npy", "not numpy at all");
  for (const char* name : {"cut.npy", "foreign.npy"}) {
    try {
      read_npy_f64(d / name);
      ADD_FAILURE() << name << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(read_npy_i32(d / "x.npy"), InputError);  // float64 read as int32
  EXPECT_THROW(read_npy_f64(d / "missing.npy"), InputError);
  fs::remove_all(d);
}
