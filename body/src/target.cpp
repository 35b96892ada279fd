#include "vfit/body/target.hpp"

#include "vfit/core/atomic_file.hpp"
#include "vfit/core/error.hpp"

#include <charconv>
#include <cmath>
#include <string_view>

namespace vfit::body {

namespace {
const char* skip_space(const char* p, const char* end) {
  while (p < end && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
  return p;
}
}  // namespace

Target read_target(const std::filesystem::path& file, int num_vertices) {
  const std::string text = read_text(file);
  Target t;
  std::vector<float> off;
  const char* p = text.data();
  const char* end = p + text.size();
  int line = 0;
  while (p < end) {
    const char* eol = static_cast<const char*>(memchr(p, '\n', end - p));
    if (!eol) eol = end;
    ++line;
    const char* q = skip_space(p, eol);
    if (q < eol && *q != '#') {
      int idx = 0;
      float d[3];
      auto r = std::from_chars(q, eol, idx);
      bool ok = r.ec == std::errc();
      q = r.ptr;
      for (int k = 0; ok && k < 3; ++k) {
        q = skip_space(q, eol);
        auto rf = std::from_chars(q, eol, d[k]);
        ok = rf.ec == std::errc() && std::isfinite(d[k]);
        q = rf.ptr;
      }
      if (!ok || skip_space(q, eol) != eol)
        throw InputError(file, "line " + std::to_string(line) + ": expected 'index dx dy dz' with finite numbers");
      if (idx < 0 || idx >= num_vertices)
        throw InputError(file, "line " + std::to_string(line) + ": vertex index " + std::to_string(idx) +
                                   " outside the base mesh (0.." + std::to_string(num_vertices - 1) + ")");
      t.index.push_back(idx);
      off.insert(off.end(), d, d + 3);
    }
    p = eol + 1;
  }
  t.offset = Eigen::Map<Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>>(off.data(), t.index.size(), 3);
  return t;
}

}  // namespace vfit::body
