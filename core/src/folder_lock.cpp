#include "vfit/core/folder_lock.hpp"

#include "vfit/core/error.hpp"

#include <cerrno>
#include <csignal>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace vfit {
namespace fs = std::filesystem;

namespace {
std::string host_name() {
  char h[256] = {};
  if (::gethostname(h, sizeof h - 1) != 0) return "unknown";
  return h;
}
bool alive(long pid) { return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM); }

/// Removes atomic_file's temporaries `.tmp-PID-…` of dead processes directly in `folder` and in
/// its subfolders one level down.
void remove_stale_temporaries(const fs::path& folder) {
  std::error_code ec;
  auto sweep = [&](const fs::path& dir) {
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      const std::string name = e.path().filename().string();
      if (name.rfind(".tmp-", 0) != 0) continue;
      const long pid = std::strtol(name.c_str() + 5, nullptr, 10);
      if (!alive(pid)) fs::remove(e.path(), ec);
    }
  };
  sweep(folder);
  for (const auto& e : fs::directory_iterator(folder, ec))
    if (e.is_directory()) sweep(e.path());
}
}  // namespace

FolderLock::FolderLock(const fs::path& folder, const std::string& what, const std::string& name) : m_file(folder / name) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw IoError(folder, "cannot create folder: " + ec.message());
  const std::string me = host_name();
  for (int attempt = 0; attempt < 2; ++attempt) {
    const int fd = ::open(m_file.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
    if (fd >= 0) {
      std::ostringstream o;
      o << ::getpid() << ' ' << me << ' ' << std::time(nullptr) << ' ' << what << '\n';
      const std::string text = o.str();
      const bool ok = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
      ::close(fd);
      if (!ok) {
        fs::remove(m_file, ec);
        throw IoError(m_file, "cannot write the lock file");
      }
      if (m_took_over) remove_stale_temporaries(folder);
      return;
    }
    if (errno != EEXIST) throw IoError(m_file, std::string("cannot create the lock file: ") + std::strerror(errno));
    long pid = 0;
    long long since = 0;
    std::string host, owner;
    {
      std::ifstream in(m_file);
      in >> pid >> host >> since;
      std::getline(in, owner);
    }
    if (host == me && !alive(pid)) {  // a killed run: take its lock over
      fs::remove(m_file, ec);
      m_took_over = true;
      continue;
    }
    std::ostringstream m;
    m << "in use by" << (owner.empty() ? std::string(" another run") : owner) << " (process " << pid << " on " << host
      << "); wait for it to finish, or remove " << m_file.string() << " if that process is gone";
    throw InputError(folder, m.str());
  }
  throw IoError(m_file, "cannot take over the lock file");
}

FolderLock::~FolderLock() {
  std::error_code ec;
  fs::remove(m_file, ec);
}

}  // namespace vfit
