#include "vfit/core/atomic_file.hpp"
#include "vfit/core/error.hpp"
#include "vfit/core/sidecar.hpp"

#include <gtest/gtest.h>

#include <fstream>

using namespace vfit;
namespace fs = std::filesystem;

TEST(AtomicFile, FailedWriteLeavesTargetUntouchedAndNoTempFile) {
  const fs::path dir = fs::temp_directory_path() / ("vfit_test_atomic_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const fs::path target = dir / "a.txt";
  write_text_atomic(target, "old");
  EXPECT_THROW(atomic_write(target,
                            [](const fs::path& tmp) {
                              std::ofstream(tmp) << "half";
                              throw IoError(tmp, "simulated failure");
                            }),
               IoError);
  EXPECT_EQ(read_text(target), "old");
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);
}

TEST(Sidecar, WritesParametersAndVersion) {
  const fs::path dir = fs::temp_directory_path() / ("vfit_test_sidecar_" + std::to_string(::getpid()));
  const fs::path art = dir / "x.obj";
  write_sidecar(art, {{"seed", 7}});
  const auto j = read_json(sidecar_path(art));
  EXPECT_EQ(j.at("seed").get<int>(), 7);
  EXPECT_TRUE(j.contains("vfit_version"));
}

TEST(Sidecar, MalformedJsonNamesTheFile) {
  const fs::path f = fs::temp_directory_path() / ("vfit_bad_" + std::to_string(::getpid()) + ".json");
  std::ofstream(f) << "{ \"a\": ";
  try {
    read_json(f);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(f.filename().string()), std::string::npos);
  }
}
