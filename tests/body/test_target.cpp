#include "vfit/body/target.hpp"
#include "vfit/core/error.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace vfit;
namespace fs = std::filesystem;

namespace {
fs::path write_tmp(const std::string& name, const std::string& text) {
  const fs::path f = fs::temp_directory_path() / ("vfit_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(f) << text;
  return f;
}
}  // namespace

TEST(Target, ParsesCommentsAndOffsets) {
  const auto f = write_tmp("ok.target", "# header\n# basemesh hm08\n3 0.5 -0.25 1e-3\n\n7 0 0 2\n");
  const auto t = body::read_target(f, 10);
  ASSERT_EQ(t.index.size(), 2u);
  EXPECT_EQ(t.index[1], 7);
  EXPECT_FLOAT_EQ(t.offset(0, 1), -0.25f);
  EXPECT_FLOAT_EQ(t.offset(1, 2), 2.0f);
}

TEST(Target, MalformedLineNamesFileAndLine) {
  const auto f = write_tmp("bad.target", "# c\n1 0 0 0\n2 0.1 oops 0\n");
  try {
    body::read_target(f, 10);
    FAIL();
  } catch (const InputError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("bad.target"), std::string::npos);
    EXPECT_NE(w.find("line 3"), std::string::npos);
  }
}

TEST(Target, IndexOutsideBaseMeshAndNaNAreRejected) {
  EXPECT_THROW(body::read_target(write_tmp("range.target", "12 0 0 0\n"), 10), InputError);
  EXPECT_THROW(body::read_target(write_tmp("neg.target", "-1 0 0 0\n"), 10), InputError);
  EXPECT_THROW(body::read_target(write_tmp("nan.target", "1 nan 0 0\n"), 10), InputError);
}
