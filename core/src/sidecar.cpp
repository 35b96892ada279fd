#include "vfit/core/sidecar.hpp"

#include "vfit/core/atomic_file.hpp"
#include "vfit/core/error.hpp"
#include "vfit/core/paths.hpp"

#include <chrono>
#include <ctime>

namespace vfit {
namespace fs = std::filesystem;

fs::path sidecar_path(const fs::path& artefact) { return fs::path(artefact.string() + ".json"); }

void write_json_atomic(const fs::path& file, const nlohmann::json& doc) {
  write_text_atomic(file, doc.dump(2) + "\n");
}

void write_sidecar(const fs::path& artefact, nlohmann::json params) {
  params["vfit_version"] = version_string();
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  params["created"] = buf;
  write_json_atomic(sidecar_path(artefact), params);
}

nlohmann::json read_json(const fs::path& file) {
  const std::string text = read_text(file);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // nlohmann's message is "[json.exception.parse_error.101] parse error at line L, column C:
    // syntax error while parsing ... - WHY; last read: ..."; keep the position and the reason.
    std::string what = e.what();
    const auto at = what.find("at line ");
    what = at == std::string::npos ? what.substr(what.find(']') == std::string::npos ? 0 : what.find(']') + 2) : what.substr(at);
    const auto syntax = what.find("syntax error while parsing ");
    if (syntax != std::string::npos) what.replace(syntax, 27, "in ");
    throw InputError(file, "malformed JSON " + what);
  } catch (const nlohmann::json::out_of_range& e) {
    // e.g. "number overflow parsing '1e999'": a number beyond double range.
    const std::string what = e.what();
    const auto q = what.find("parsing '");
    throw InputError(file, "a number out of double range" + (q == std::string::npos ? std::string() : " (" + what.substr(q) + ")"));
  }
}

}  // namespace vfit
