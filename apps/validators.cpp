#include "validators.hpp"

#include "vfit/core/error.hpp"
#include "vfit/core/sidecar.hpp"

#include <filesystem>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

namespace vfit::app {

namespace {
/// The number in `s`, or NaN (with `why` set) when it is not one finite number alone.
double parse(const std::string& s, std::string& why) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::out_of_range&) {
    why = "out of double range";
    return NAN;
  } catch (const std::exception&) {
    why = "not a number";
    return NAN;
  }
  if (used != s.size()) {
    why = "not a number (trailing \"" + s.substr(used) + "\")";
    return NAN;
  }
  if (!std::isfinite(v)) {
    why = "not a finite number";
    return NAN;
  }
  return v;
}
std::string fmt(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}
}  // namespace

CLI::Validator in_range(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& s) -> std::string {
        std::string why;
        const double v = parse(s, why);
        if (!why.empty()) return s + ": " + why + "; allowed: " + fmt(lo) + " to " + fmt(hi);
        if (v < lo || v > hi) return s + ": allowed: " + fmt(lo) + " to " + fmt(hi);
        return {};
      },
      "in [" + fmt(lo) + ", " + fmt(hi) + "]");
}

CLI::Validator above(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& s) -> std::string {
        std::string why;
        const double v = parse(s, why);
        const std::string allowed = "allowed: above " + fmt(lo) + (hi < 1e300 ? " and at most " + fmt(hi) : std::string());
        if (!why.empty()) return s + ": " + why + "; " + allowed;
        if (!(v > lo) || v > hi) return s + ": " + allowed;
        return {};
      },
      hi < 1e300 ? "in (" + fmt(lo) + ", " + fmt(hi) + "]" : "> " + fmt(lo));
}

CLI::Validator thousandths(double lo, double hi) {
  const CLI::Validator check = in_range(lo, hi);
  return CLI::Validator(
      [check](std::string& s) -> std::string {
        std::string t = s;
        std::string err = check(t);
        if (!err.empty()) return err;
        s = std::to_string(std::stod(s) / 1000);
        return {};
      },
      "in [" + fmt(lo) + ", " + fmt(hi) + "]");
}

CLI::Validator shard_spec() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        int k = -1, n = -1, used = 0;
        if (std::sscanf(s.c_str(), "%d/%d%n", &k, &n, &used) != 2 || used != static_cast<int>(s.size()))
          return s + ": expected K/N with whole numbers, e.g. 3/8";
        if (n < 1 || k < 0 || k >= n) return s + ": expected 0 <= K < N";
        return {};
      },
      "K/N");
}

void refuse_overwrite(const std::string& option, const std::string& output, const std::vector<std::string>& inputs) {
  namespace fs = std::filesystem;
  auto canon = [](const fs::path& p) { return fs::weakly_canonical(fs::absolute(p)); };
  const fs::path out = canon(output), out_side = canon(sidecar_path(output));
  for (const std::string& in : inputs) {
    if (in.empty()) continue;
    const fs::path p = canon(in), p_side = canon(sidecar_path(in));
    if (out == p || out == p_side || out_side == p || out_side == p_side)
      throw InputError(output, option + " " + output + " would overwrite the input " + in + " (or its sidecar); write elsewhere");
  }
}

void refuse_overwrite_in(const std::string& option, const std::string& output, const std::string& folder) {
  namespace fs = std::filesystem;
  std::error_code ec;
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(folder, ec))
    if (e.is_regular_file()) files.push_back(e.path().string());
  refuse_overwrite(option, output, files);
}

}  // namespace vfit::app
