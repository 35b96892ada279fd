#pragma once
/// \file sidecar.hpp
/// Every generated artefact gets a sidecar JSON `<file>.json` with its parameters, seed and the
/// code version, so any file can be traced back to how it was made.
#include <nlohmann/json.hpp>

#include <filesystem>

namespace vfit {

/// The sidecar path of an artefact: "<file>.json".
std::filesystem::path sidecar_path(const std::filesystem::path& artefact);
/// Atomically writes `params` (with "vfit_version" and "created" added) beside `artefact`.
void write_sidecar(const std::filesystem::path& artefact, nlohmann::json params);
/// Atomically writes a JSON document (pretty-printed).
void write_json_atomic(const std::filesystem::path& file, const nlohmann::json& doc);
/// Reads a JSON document; throws InputError naming the file and the parse error.
nlohmann::json read_json(const std::filesystem::path& file);

}  // namespace vfit
