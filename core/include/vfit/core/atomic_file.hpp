#pragma once
/// \file atomic_file.hpp
/// Atomic writes: data goes to a temporary file beside the target, which is renamed over the
/// target only when complete, so an interrupted or failed run never leaves a partial file.
#include <filesystem>
#include <functional>
#include <string>

namespace vfit {

/// Calls `write(tmp)` with a temporary path in the target's folder (creating the folder), then
/// renames it to `target`. If `write` throws, the temporary file is removed and the exception
/// propagates; `target` is untouched.
void atomic_write(const std::filesystem::path& target,
                  const std::function<void(const std::filesystem::path& tmp)>& write);

/// Atomically writes `text` to `target`.
/// Creates the folder that will hold `target` (and its parents); throws IoError naming it when
/// that is impossible (a file in the way, no permission). Commands call it for every output
/// before writing any, so a bad path fails before the first file is written.
void ensure_parent_dir(const std::filesystem::path& target);

void write_text_atomic(const std::filesystem::path& target, const std::string& text);

/// Atomically writes raw bytes to `target`.
void write_bytes_atomic(const std::filesystem::path& target, const void* data, size_t size);

/// Reads a whole file; throws IoError naming the file if it cannot be read.
std::string read_text(const std::filesystem::path& file);

}  // namespace vfit
