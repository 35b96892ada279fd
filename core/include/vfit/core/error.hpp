#pragma once
/// \file error.hpp
/// Exceptions thrown by every vfit library. Libraries throw; only `apps/` turns them into exit
/// codes. Each message names the file (or stage) and the problem, so a user can act on it.
#include <filesystem>
#include <stdexcept>
#include <string>

namespace vfit {

/// Base class of every vfit error.
class Error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// Bad input data: a malformed file, a wrong topology, non-finite values, an out-of-range request.
/// The message is "FILE: problem" when a file is involved.
class InputError : public Error {
public:
  explicit InputError(const std::string& what) : Error(what) {}
  InputError(const std::filesystem::path& file, const std::string& what)
      : Error(file.string() + ": " + what), m_file(file) {}
  /// The offending file, empty when the input did not come from a file.
  const std::filesystem::path& file() const { return m_file; }

private:
  std::filesystem::path m_file;
};

/// An I/O failure (cannot open, cannot write, cannot rename).
class IoError : public Error {
public:
  IoError(const std::filesystem::path& file, const std::string& what)
      : Error(file.string() + ": " + what) {}
};

}  // namespace vfit
