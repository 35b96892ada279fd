#include "vfit/core/error.hpp"
#include "vfit/core/folder_lock.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sys/wait.h>
#include <unistd.h>

using namespace vfit;
namespace fs = std::filesystem;

namespace {
fs::path fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("vfit_lock_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  return d;
}
std::string host() {
  char h[256] = {};
  ::gethostname(h, sizeof h - 1);
  return h;
}
/// The id of a process that has exited (a child reaped).
long dead_pid() {
  const pid_t p = ::fork();
  if (p == 0) ::_exit(0);
  ::waitpid(p, nullptr, 0);
  return p;
}
}  // namespace

TEST(FolderLock, OneHolderAtATimeAndReleasedOnScopeExit) {
  const fs::path d = fresh("a");
  {
    const FolderLock lock(d, "vfit dataset");
    EXPECT_TRUE(fs::exists(d / ".vfit-lock"));
    EXPECT_FALSE(lock.took_over());
    try {
      const FolderLock again(d, "vfit dataset");
      ADD_FAILURE() << "a second lock on a held folder";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("in use by vfit dataset (process " + std::to_string(::getpid())), std::string::npos) << e.what();
    }
    const FolderLock other_name(d, "shard 1", ".vfit-lock-shard-1-of-2");  // another shard's lock
  }
  EXPECT_FALSE(fs::exists(d / ".vfit-lock"));
  EXPECT_FALSE(fs::exists(d / ".vfit-lock-shard-1-of-2"));
  fs::remove_all(d);
}

TEST(FolderLock, AKilledRunsLockAndTemporariesAreTakenOver) {
  const fs::path d = fresh("b");
  fs::create_directories(d / "drapes");
  const long dead = dead_pid();
  std::ofstream(d / ".vfit-lock") << dead << ' ' << host() << " 0 vfit dataset\n";
  std::ofstream(d / "drapes" / (".tmp-" + std::to_string(dead) + "-3-body_000.json")) << "{";
  std::ofstream(d / (".tmp-" + std::to_string(::getpid()) + "-0-mine.json")) << "{";  // a live writer's: kept
  {
    const FolderLock lock(d, "vfit dataset");
    EXPECT_TRUE(lock.took_over());
  }
  EXPECT_FALSE(fs::exists(d / "drapes" / (".tmp-" + std::to_string(dead) + "-3-body_000.json")));
  EXPECT_TRUE(fs::exists(d / (".tmp-" + std::to_string(::getpid()) + "-0-mine.json")));
  // A lock from another host is never taken over.
  std::ofstream(d / ".vfit-lock") << dead << " some-other-host 0 vfit dataset\n";
  EXPECT_THROW(FolderLock(d, "vfit dataset"), InputError);
  fs::remove_all(d);
}
