#pragma once
/// \file hash.hpp
/// FNV-1a 64, the checksum of vfit's binary files (rule files) and the identity of a pattern
/// file in a rule (Fowler, Noll & Vo; not cryptographic).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

namespace vfit {

/// FNV-1a 64 of `n` bytes.
std::uint64_t fnv1a64(const void* data, std::size_t n);

/// Hex FNV-1a 64 of a file's bytes. Throws IoError.
std::string file_hash(const std::filesystem::path& file);

}  // namespace vfit
