#include "vfit/core/paths.hpp"

#include <cstdlib>
#include <mutex>
#include <system_error>

namespace vfit {

namespace fs = std::filesystem;

namespace {

std::mutex g_mutex;
fs::path g_data, g_patterns;

/// `<prefix>/share/vfit/<name>` of the running program (`<prefix>/bin/<exe>`), if it exists.
fs::path beside_program(const char* name) {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const fs::path dir = exe.parent_path().parent_path() / "share" / "vfit" / name;
  return fs::is_directory(dir, ec) ? dir : fs::path();
}

fs::path find(const fs::path& set, const char* env_name, const char* name, const char* source, const char* prefix) {
  if (!set.empty()) return set;
  if (const char* env = std::getenv(env_name); env && *env) return env;
  if (fs::path p = beside_program(name); !p.empty()) return p;
  std::error_code ec;
  if (fs::is_directory(source, ec)) return source;
  return fs::path(prefix) / "share" / "vfit" / name;
}

}  // namespace

fs::path data_dir() {
  std::lock_guard<std::mutex> lock(g_mutex);
  return find(g_data, "VFIT_DATA_DIR", "data", VFIT_DEFAULT_DATA_DIR, VFIT_INSTALL_PREFIX);
}

fs::path pattern_dir() {
  std::lock_guard<std::mutex> lock(g_mutex);
  return find(g_patterns, "VFIT_PATTERN_DIR", "patterns", VFIT_DEFAULT_PATTERN_DIR, VFIT_INSTALL_PREFIX);
}

void set_data_dir(const fs::path& dir) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_data = dir;
}

void set_pattern_dir(const fs::path& dir) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_patterns = dir;
}

}  // namespace vfit
