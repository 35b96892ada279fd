#pragma once
/// \file json_fields.hpp
/// Fields of an input JSON file, checked where they are read. A `JsonFields` is a node of a
/// parsed document together with the file it came from and its path in the document
/// ("bodies[3].sliders.weight"); every reader checks the type and the range and throws an
/// InputError of the form
///
///     FILE: FIELD = VALUE: what is allowed
///
/// (or `FILE: FIELD: missing`), never a JSON library exception. Numbers must be finite (a
/// number beyond double range is refused when the file is parsed: core/sidecar.hpp read_json),
/// counts are checked against a stated limit before anything is allocated for them.
///
/// Used by every reader of vfit's own JSON inputs: scenes, fabrics, body manifests and sidecars,
/// drape-dataset indexes and rule headers. (Patterns keep their own reader: their errors name
/// the panel and the point, patterns/FORMAT.md.)
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <vector>

namespace vfit {

class JsonFields {
public:
  /// `node` must outlive this object and every field taken from it. `file` may be empty (the
  /// document did not come from a file: messages then start at the field).
  JsonFields(const nlohmann::json& node, std::filesystem::path file, std::string path = "");

  const nlohmann::json& json() const { return *m_node; }
  const std::filesystem::path& file() const { return m_file; }
  /// The field's path in the document ("" for the root).
  const std::string& path() const { return m_path; }

  bool has(const std::string& key) const;
  /// Member `key` of this object (required): "FILE: PATH.key: missing" when absent, "FILE: PATH =
  /// ...: must be an object" when this is not an object.
  JsonFields at(const std::string& key) const;
  /// Element `i` of this array (checked against size()).
  JsonFields at(std::size_t i) const;
  /// This node as an array of at most `max` elements (refused with the count above it).
  std::size_t array_size(std::size_t max) const;
  /// This node as an object: its keys, at most `max` of them.
  std::vector<std::string> keys(std::size_t max) const;

  /// This node as a finite number in [lo, hi]; `unit` is printed after the bounds ("cm").
  double number(double lo, double hi, const char* unit = "") const;
  /// This node as an integer in [lo, hi] (a number with a fraction is refused).
  std::int64_t integer(std::int64_t lo, std::int64_t hi) const;
  /// This node as a string of at most `max_length` characters, non-empty unless `may_be_empty`.
  std::string string(std::size_t max_length = 256, bool may_be_empty = false) const;
  /// This node as one of the strings in `allowed`.
  std::string one_of(std::initializer_list<const char*> allowed) const;
  bool boolean() const;
  /// This node as [x, y, z], each a finite number in [lo, hi].
  Eigen::Vector3d vec3(double lo, double hi, const char* unit = "") const;

  /// Member `key`, or `fallback` when absent (present: checked as above).
  double number(const std::string& key, double lo, double hi, double fallback, const char* unit = "") const;
  std::int64_t integer(const std::string& key, std::int64_t lo, std::int64_t hi, std::int64_t fallback) const;
  std::string string(const std::string& key, const std::string& fallback, std::size_t max_length = 256) const;
  bool boolean(const std::string& key, bool fallback) const;

  /// Throws "FILE: PATH = VALUE: why".
  [[noreturn]] void fail(const std::string& why) const;

private:
  [[noreturn]] void missing(const std::string& path) const;
  const nlohmann::json* m_node;
  std::filesystem::path m_file;
  std::string m_path;
};

}  // namespace vfit
