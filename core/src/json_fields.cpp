#include "vfit/core/json_fields.hpp"

#include "vfit/core/error.hpp"

#include <cmath>
#include <sstream>

namespace vfit {

namespace {
/// A value as it would appear in the file, shortened when long.
std::string shown(const nlohmann::json& j) {
  std::string s = j.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}
std::string bound(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}
}  // namespace

JsonFields::JsonFields(const nlohmann::json& node, std::filesystem::path file, std::string path)
    : m_node(&node), m_file(std::move(file)), m_path(std::move(path)) {}

void JsonFields::fail(const std::string& why) const {
  const std::string what = (m_path.empty() ? std::string("(document)") : m_path) + " = " + shown(*m_node) + ": " + why;
  if (m_file.empty()) throw InputError(what);
  throw InputError(m_file, what);
}

void JsonFields::missing(const std::string& path) const {
  if (m_file.empty()) throw InputError(path + ": missing");
  throw InputError(m_file, path + ": missing");
}

bool JsonFields::has(const std::string& key) const { return m_node->is_object() && m_node->contains(key); }

JsonFields JsonFields::at(const std::string& key) const {
  if (!m_node->is_object()) fail("must be an object");
  const std::string p = m_path.empty() ? key : m_path + "." + key;
  const auto it = m_node->find(key);
  if (it == m_node->end()) missing(p);
  return JsonFields(*it, m_file, p);
}

JsonFields JsonFields::at(std::size_t i) const {
  if (!m_node->is_array()) fail("must be an array");
  if (i >= m_node->size()) missing(m_path + "[" + std::to_string(i) + "]");
  return JsonFields((*m_node)[i], m_file, m_path + "[" + std::to_string(i) + "]");
}

std::size_t JsonFields::array_size(std::size_t max) const {
  if (!m_node->is_array()) fail("must be an array");
  if (m_node->size() > max) fail(std::to_string(m_node->size()) + " elements; at most " + std::to_string(max));
  return m_node->size();
}

std::vector<std::string> JsonFields::keys(std::size_t max) const {
  if (!m_node->is_object()) fail("must be an object");
  if (m_node->size() > max) fail(std::to_string(m_node->size()) + " members; at most " + std::to_string(max));
  std::vector<std::string> k;
  for (auto it = m_node->begin(); it != m_node->end(); ++it) k.push_back(it.key());
  return k;
}

double JsonFields::number(double lo, double hi, const char* unit) const {
  if (!m_node->is_number()) fail("not a number");
  const double v = m_node->get<double>();
  const std::string u = *unit ? std::string(" ") + unit : "";
  if (!std::isfinite(v) || v < lo || v > hi) fail("allowed " + bound(lo) + " to " + bound(hi) + u);
  return v;
}

std::int64_t JsonFields::integer(std::int64_t lo, std::int64_t hi) const {
  if (!m_node->is_number()) fail("not a number");
  if (!m_node->is_number_integer()) {
    const double v = m_node->get<double>();
    if (!std::isfinite(v) || v != std::floor(v)) fail("must be a whole number");
    if (v < static_cast<double>(lo) || v > static_cast<double>(hi))
      fail("allowed " + std::to_string(lo) + " to " + std::to_string(hi));
    return static_cast<std::int64_t>(v);
  }
  if (m_node->is_number_unsigned() && m_node->get<std::uint64_t>() > static_cast<std::uint64_t>(hi))
    fail("allowed " + std::to_string(lo) + " to " + std::to_string(hi));
  const std::int64_t v = m_node->get<std::int64_t>();
  if (v < lo || v > hi) fail("allowed " + std::to_string(lo) + " to " + std::to_string(hi));
  return v;
}

std::string JsonFields::string(std::size_t max_length, bool may_be_empty) const {
  if (!m_node->is_string()) fail("must be a string");
  const std::string& s = m_node->get_ref<const std::string&>();
  if (s.empty() && !may_be_empty) fail("must not be empty");
  if (s.size() > max_length) fail("longer than " + std::to_string(max_length) + " characters");
  return s;
}

std::string JsonFields::one_of(std::initializer_list<const char*> allowed) const {
  if (!m_node->is_string()) fail("must be a string");
  const std::string& s = m_node->get_ref<const std::string&>();
  std::string list;
  for (const char* a : allowed) {
    if (s == a) return s;
    list += (list.empty() ? "" : ", ") + std::string(a);
  }
  fail("allowed " + list);
}

bool JsonFields::boolean() const {
  if (!m_node->is_boolean()) fail("must be true or false");
  return m_node->get<bool>();
}

Eigen::Vector3d JsonFields::vec3(double lo, double hi, const char* unit) const {
  if (!m_node->is_array() || m_node->size() != 3) fail(std::string("must be [x, y, z]") + (*unit ? std::string(" in ") + unit : ""));
  return {at(std::size_t{0}).number(lo, hi, unit), at(1).number(lo, hi, unit), at(2).number(lo, hi, unit)};
}

double JsonFields::number(const std::string& key, double lo, double hi, double fallback, const char* unit) const {
  return has(key) ? at(key).number(lo, hi, unit) : fallback;
}
std::int64_t JsonFields::integer(const std::string& key, std::int64_t lo, std::int64_t hi, std::int64_t fallback) const {
  return has(key) ? at(key).integer(lo, hi) : fallback;
}
std::string JsonFields::string(const std::string& key, const std::string& fallback, std::size_t max_length) const {
  return has(key) ? at(key).string(max_length) : fallback;
}
bool JsonFields::boolean(const std::string& key, bool fallback) const { return has(key) ? at(key).boolean() : fallback; }

}  // namespace vfit
