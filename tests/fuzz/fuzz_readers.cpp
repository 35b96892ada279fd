// In-process mutation fuzzing of vfit's readers (issue 17): pattern JSON, scene JSON, OBJ / PLY
// meshes, rule files (checksum recomputed after each mutation, so that the parser behind it is
// reached), .npy arrays, body manifests and fabrics. Each mutated input must be read or refused
// with a vfit::Error in vfit's words; any other exception, or a refusal that quotes a JSON
// library message ("[json.exception..."), is a finding (and a crash or hang fails the run).
// Deterministic from --seed.
//
//   build/tests/fuzz_readers [--runs N | --seconds S] [--seed N] [--reader pattern|scene|mesh|rule|npy|manifest|fabric]
//                            [--regressions DIR]
// --regressions: every file there (the crashers found so far: tests/fuzz/regressions) must first be
// refused with a vfit::Error, by the reader its name and extension pick.
// The test suite runs a fixed number of inputs per reader (Fuzz.Readers: the same inputs on every
// machine); bench/fuzz.sh runs for a time per reader.
#include "vfit/body/body_dataset.hpp"
#include "vfit/core/error.hpp"
#include "vfit/core/hash.hpp"
#include "vfit/core/mesh_io.hpp"
#include "vfit/core/npy.hpp"
#include "vfit/core/paths.hpp"
#include "vfit/learn/rule.hpp"
#include "vfit/patterns/pattern.hpp"
#include "vfit/sim/fabric.hpp"
#include "vfit/sim/scene.hpp"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

using namespace vfit;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
void spit(const fs::path& f, const std::string& s) { std::ofstream(f, std::ios::binary) << s; }

/// One random mutation: flip / set / insert / delete bytes, splice a special token into text,
/// duplicate or truncate.
std::string mutate(std::string s, std::mt19937_64& rng, bool text) {
  static const char* tokens[] = {"1e308", "-1e308", "1e999", "-1", "0", "nan", "NaN", "-0", "2147483648", "-2147483649",
                                 "null", "\"\"", "[]", "{}", "true", "\"x\"", "[1e308, 1e308]", "0.0000001", "99999999"};
  auto pos = [&](size_t n) { return n ? std::uniform_int_distribution<size_t>(0, n - 1)(rng) : 0; };
  const int n_mut = 1 + static_cast<int>(rng() % 4);
  for (int k = 0; k < n_mut; ++k) {
    switch (rng() % (text ? 7 : 5)) {
      case 0: if (!s.empty()) s[pos(s.size())] ^= static_cast<char>(1 << (rng() % 8)); break;
      case 1: if (!s.empty()) s[pos(s.size())] = static_cast<char>(rng()); break;
      case 2: s.insert(pos(s.size() + 1), 1, static_cast<char>(rng())); break;
      case 3: if (!s.empty()) { const size_t p = pos(s.size()); s.erase(p, std::min<size_t>(1 + rng() % 16, s.size() - p)); } break;
      case 4: s.resize(pos(s.size() + 1)); break;
      default: {  // text: replace a number (or any token) with a special one
        size_t p = pos(s.size());
        while (p < s.size() && !(std::isdigit(static_cast<unsigned char>(s[p])) || s[p] == '"')) ++p;
        size_t q = p;
        while (q < s.size() && (std::isalnum(static_cast<unsigned char>(s[q])) || s[q] == '.' || s[q] == '-' || s[q] == '+')) ++q;
        s.replace(p, q - p, tokens[rng() % (sizeof tokens / sizeof *tokens)]);
      }
    }
  }
  return s;
}

/// The rule file's FNV-1a trailer, recomputed (rule.hpp's format).
void fix_rule_checksum(std::string& s) {
  if (s.size() < 8) return;
  const std::uint64_t h = fnv1a64(s.data(), s.size() - 8);
  std::memcpy(s.data() + s.size() - 8, &h, 8);
}

learn::Rule tiny_rule() {
  learn::Rule r;
  r.garment = "sheet";
  r.size = "M";
  r.body_pca.mean = Eigen::VectorXd::Zero(6);
  r.body_pca.basis = Eigen::MatrixXd::Identity(6, 2);
  r.body_pca.variance = Eigen::VectorXd::Ones(2);
  r.garment_pca.mean = Eigen::VectorXd::LinSpaced(12, 0, 1);
  r.garment_pca.basis = Eigen::MatrixXd::Identity(12, 2);
  r.garment_pca.variance = Eigen::VectorXd::Ones(2);
  r.body_scale.mean = r.garment_scale.mean = Eigen::VectorXd::Zero(2);
  r.body_scale.scale = r.garment_scale.scale = Eigen::VectorXd::Ones(2);
  r.net.W1 = Eigen::MatrixXd::Constant(3, 2, 0.1);
  r.net.b1 = Eigen::VectorXd::Zero(3);
  r.net.W2 = Eigen::MatrixXd::Constant(2, 3, 0.1);
  r.net.b2 = Eigen::VectorXd::Zero(2);
  r.net.W0 = Eigen::MatrixXd::Identity(2, 2);
  r.garment_faces.resize(2, 3);
  r.garment_faces << 0, 1, 2, 0, 2, 3;
  r.garment_rest.rest.resize(2, 4);
  r.garment_rest.rest << 0.1, 0, 0, 0.1, 0.1, 0, 0.1, 0.1;
  r.garment_rest.feature = Eigen::VectorXi::Zero(4);
  r.garment_rest.fabric = "cotton_jersey";
  r.garment_rest.stretch_warp = 140;
  r.garment_rest.stretch_weft = 90;
  r.garment_rest.shear = 30;
  r.garment_rest.stretch_limit = 0.05;
  r.garment_rest.pattern_hash = "0123456789abcdef";
  return r;
}

/// A one-body manifest as `vfit bodies` writes it.
std::string seed_manifest() {
  body::BodyRecord r;
  r.id = "body_000";
  r.split = "train";
  r.size = body::SizeClass::M;
  r.measurements = {1.62, 0.84, 0.74, 0.66, 0.92, 0.38, 0.55, 0.74};
  r.joints = {{"pelvis", {0, 0.95, 0}}, {"neck", {0, 1.42, -0.02}}};
  nlohmann::json m = {{"format", "vfit-body-dataset"}, {"version", 1},   {"seed", 2026},
                      {"per_class", 1},               {"test_per_class", 0}, {"bodies", {body::to_json(r)}}};
  return m.dump(1);
}

struct Reader {
  const char* name;
  std::vector<std::string> seeds;
  std::string ext;
  bool text;
  std::function<void(const fs::path&)> read;
  std::function<void(std::string&)> fix;  // after mutation (e.g. the rule checksum)
};

}  // namespace

int main(int argc, char** argv) {
  double seconds = 5;
  long max_runs = 0;
  unsigned long long seed = 1;
  std::string only, regressions;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--seconds")) seconds = std::stod(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--runs")) max_runs = std::stol(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--seed")) seed = std::stoull(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--reader")) only = argv[i + 1];
    else if (!std::strcmp(argv[i], "--regressions")) regressions = argv[i + 1];
  }
  const fs::path dir = fs::temp_directory_path() / ("vfit-fuzz-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  // Seed corpus: the shipped inputs and small files written by vfit itself.
  const fs::path src = data_dir().parent_path();
  learn::write_rule(dir / "seed.rule", tiny_rule());
  TriMesh quad{RowMatrixX3d(4, 3), RowMatrixX3i(2, 3)};
  quad.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  quad.F << 0, 1, 2, 0, 2, 3;
  write_mesh(dir / "seed.obj", quad);
  write_mesh(dir / "seed.ply", quad);
  const double npy_data[6] = {1, 2, 3, 4, 5, 6};
  write_npy(dir / "seed.npy", npy_data, {2, 3});
  std::vector<Reader> readers = {
      {"pattern", {slurp(src / "patterns/tshirt.json"), slurp(src / "patterns/dress.json")}, ".json", true,
       [](const fs::path& f) { patterns::load_pattern(f, "M"); }, {}},
      {"scene", {slurp(src / "sim/scenes/sphere_drop.json"), slurp(src / "sim/scenes/pinned_sheet.json")}, ".json", true,
       [](const fs::path& f) { sim::load_scene(f); }, {}},
      {"mesh", {slurp(dir / "seed.obj"), slurp(dir / "seed.ply")}, "", false, [](const fs::path& f) { read_mesh(f); }, {}},
      {"rule", {slurp(dir / "seed.rule")}, ".rule", false, [](const fs::path& f) { learn::read_rule(f); }, fix_rule_checksum},
      {"npy", {slurp(dir / "seed.npy")}, ".npy", false, [](const fs::path& f) { read_npy_f64(f); }, {}},
      {"manifest", {seed_manifest()}, ".json", true,
       [](const fs::path& f) {
         const fs::path d = f.parent_path() / "manifest-dir";
         fs::create_directories(d);
         fs::copy_file(f, d / "manifest.json", fs::copy_options::overwrite_existing);
         body::read_body_manifest(d);
       },
       {}},
      {"fabric", {slurp(src / "data/fabrics/cotton_jersey.json"), slurp(src / "data/fabrics/woven_cotton_poly.json")}, ".json",
       true, [](const fs::path& f) { sim::load_fabric(f.string()); }, {}},
  };
  int findings = 0;
  if (!regressions.empty()) {
    int n = 0;
    for (const auto& e : fs::directory_iterator(regressions)) {
      const std::string name = e.path().filename().string(), ext = e.path().extension().string();
      const char* reader = ext == ".rule" ? "rule" : ext == ".ply" || ext == ".obj" ? "mesh" : ext == ".npy" ? "npy"
                           : name.rfind("pattern", 0) == 0 ? "pattern" : name.rfind("manifest", 0) == 0 ? "manifest"
                           : name.rfind("fabric", 0) == 0 ? "fabric" : "scene";
      for (const Reader& r : readers)
        if (!std::strcmp(r.name, reader)) {
          ++n;
          try {
            r.read(e.path());
            ++findings;
            std::printf("REGRESSION %s: accepted by the %s reader (it must be refused)\n", name.c_str(), reader);
          } catch (const Error& err) {
            std::printf("regression %-36s refused: %s\n", name.c_str(), err.what());
          } catch (const std::exception& err) {
            ++findings;
            std::printf("REGRESSION %s: %s (not a vfit::Error)\n", name.c_str(), err.what());
          }
        }
    }
    std::printf("%d regression inputs\n", n);
  }
  std::mt19937_64 rng(seed);
  for (const Reader& r : readers) {
    if (!only.empty() && only != r.name) continue;
    long runs = 0, accepted = 0, refused = 0, unclear = 0;
    const auto t0 = std::chrono::steady_clock::now();
    while (max_runs > 0 ? runs < max_runs : std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < seconds) {
      const size_t which = rng() % r.seeds.size();
      std::string input = mutate(r.seeds[which], rng, r.text);
      if (r.fix) r.fix(input);
      // The mesh seeds are an OBJ and a PLY: keep each one's extension.
      const std::string ext = r.ext.empty() ? (which == 0 ? ".obj" : ".ply") : r.ext;
      const fs::path f = dir / (std::string("input") + ext);
      spit(f, input);
      ++runs;
      try {
        r.read(f);
        ++accepted;
      } catch (const Error& e) {
        ++refused;
        // A refusal must say what is wrong in vfit's words, not pass a JSON library's message on.
        if (std::strstr(e.what(), "[json.exception")) {
          ++findings;
          if (unclear++ < 3) std::printf("UNCLEAR %s: %s\n", r.name, e.what());
        }
      } catch (const std::exception& e) {
        ++findings;
        const fs::path keep = dir.parent_path() / ("vfit-fuzz-finding-" + std::string(r.name) + "-" + std::to_string(runs) + ext);
        spit(keep, input);
        std::printf("FINDING %s: %s (not a vfit::Error): %s\n", r.name, typeid(e).name(), e.what());
        std::printf("  input kept as %s\n", keep.c_str());
        std::fflush(stdout);
      }
    }
    std::printf("%-8s %7ld inputs in %.1f s: %ld read, %ld refused with a vfit error (%ld of them quoting a JSON library message)\n",
                r.name, runs, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), accepted, refused, unclear);
    std::fflush(stdout);
  }
  fs::remove_all(dir);
  std::printf("%d findings\n", findings);
  return findings ? 1 : 0;
}
