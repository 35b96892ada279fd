#pragma once
/// \file folder_lock.hpp
/// One writer per output folder: a lock file `FOLDER/.vfit-lock` holding the owner's process id,
/// host and start time, created exclusively (O_CREAT | O_EXCL) and removed when the lock goes out
/// of scope. A second run on the folder is refused with a message naming the running process; a
/// lock left by a killed run (its process gone, same host) is taken over, and the temporary files
/// that run left (atomic_file.hpp's `.tmp-PID-…`) are removed. Locks from another host are never
/// taken over (its processes cannot be checked from here).
#include <filesystem>
#include <string>

namespace vfit {

class FolderLock {
public:
  /// Creates `folder` if needed and locks it for `what` (e.g. "vfit dataset"). Throws InputError
  /// naming the folder and the owner when another live process holds it, IoError when the lock
  /// file cannot be written.
  /// `name`: the lock file's name in the folder (one lock per shard of a dataset, say).
  FolderLock(const std::filesystem::path& folder, const std::string& what, const std::string& name = ".vfit-lock");
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  /// Whether the lock was taken over from a run that had died.
  bool took_over() const { return m_took_over; }

private:
  std::filesystem::path m_file;
  bool m_took_over = false;
};

}  // namespace vfit
