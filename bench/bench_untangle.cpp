// The untangler (sim/untangle.hpp) on the stored drapes of a drape dataset: for every drape with
// self-intersecting triangle pairs, the pairs before and after, the rounds, how many vertices it
// moved and how far (mean / max), and the wall time. Figures are printed, never asserted; the
// dataset is only read. README "Where the full-resolution dresses cross themselves".
//
//   build/bench/bench_untangle --drapes out/table1-full/drapes/dress-S [--only body_064 ...]
//                              [--thickness M] [--rounds N] [--max-region-share S]
#include "vfit/core/error.hpp"
#include "vfit/core/npy.hpp"
#include "vfit/sim/untangle.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

using namespace vfit;

int main(int argc, char** argv) {
  CLI::App app{"The untangler (sim/untangle.hpp) on a drape dataset's stored drapes: crossing pairs before / after, moves, time."};
  std::string drapes;
  std::vector<std::string> only;
  sim::UntangleOptions o;
  app.add_option("--drapes", drapes, "drape dataset folder (faces.npy, drapes/<body>.npy)")->required()->check(CLI::ExistingDirectory);
  app.add_option("--only", only, "body ids (default: every drape of the folder)");
  app.add_option("--thickness", o.thickness, "m, how far past the pierced layer a moved vertex goes")->capture_default_str();
  app.add_option("--rounds", o.max_rounds, "intersection searches at most")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--contour-step", o.contour_step, "m, largest move of a contour-shrinking round")->capture_default_str();
  app.add_option("--contour-step-growth", o.contour_step_growth, "largest contour step, × --contour-step")->capture_default_str();
  app.add_option("--max-region-share", o.max_region_share, "largest region moved, share of the vertices")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    const std::filesystem::path dir(drapes);
    const auto faces = read_npy_i32(dir / "faces.npy");
    if (faces.shape.size() != 2 || faces.shape[1] != 3) throw InputError(dir / "faces.npy", "expected an F×3 array");
    RowMatrixX3i F(static_cast<Eigen::Index>(faces.shape[0]), 3);
    std::copy(faces.data.begin(), faces.data.end(), F.data());
    std::vector<std::filesystem::path> files;
    if (only.empty()) {
      for (const auto& e : std::filesystem::directory_iterator(dir / "drapes"))
        if (e.path().extension() == ".npy") files.push_back(e.path());
      std::sort(files.begin(), files.end());
    } else {
      for (const auto& id : only) files.push_back(dir / "drapes" / (id + ".npy"));
    }
    std::printf("| body | pairs before | after | rounds | vertices moved | move mean / max mm | wall s |\n|---|---|---|---|---|---|---|\n");
    int before = 0, after = 0, with = 0, left = 0;
    for (const auto& file : files) {
      const auto a = read_npy_f64(file);
      if (a.shape.size() != 2 || a.shape[1] != 3) throw InputError(file, "expected a V×3 array");
      RowMatrixX3d X(static_cast<Eigen::Index>(a.shape[0]), 3);
      std::copy(a.data.begin(), a.data.end(), X.data());
      const auto t0 = std::chrono::steady_clock::now();
      const sim::UntangleResult r = sim::untangle(X, F, o);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (r.pairs_before == 0) continue;
      ++with;
      left += r.pairs_after > 0;
      before += r.pairs_before;
      after += r.pairs_after;
      std::printf("| %s | %d | %d | %d | %d | %.2f / %.2f | %.2f |\n", file.stem().c_str(), r.pairs_before, r.pairs_after, r.rounds,
                  r.moved_vertices, 1000 * r.mean_move, 1000 * r.max_move, wall);
      std::fflush(stdout);
    }
    std::printf("\n%d drapes with crossings of %zu: %d pairs before, %d after; %d drapes still cross\n", with, files.size(), before, after, left);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_untangle: %s\n", e.what());
    return 1;
  }
  return 0;
}
