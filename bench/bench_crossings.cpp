// Where a continued drape crosses itself: drapes one body of a drape dataset from the dataset's
// reference drape (sim::drape_from, the dataset's own schedule) and counts the self-intersecting
// triangle pairs (sim/self_intersections.hpp) after every step of every phase — the morph, the
// coarse settling, the carry to the garment's own mesh and the fine relaxation — then prints
// where the final drape's pairs are (face centroids binned to 5 cm height × 10 cm width × 10 cm
// depth) and the wall time. README "Where the full-resolution dresses cross themselves".
//
//   build/bench/bench_crossings --drapes out/table1-full/drapes/dress-S --body body_064
//                               [--self-contact] [--crossing-filter] [--every N]
#include "vfit/body/body_dataset.hpp"
#include "vfit/core/blas_threads.hpp"
#include "vfit/core/error.hpp"
#include "vfit/core/sidecar.hpp"
#include "vfit/pipeline/drape_dataset.hpp"
#include "vfit/sim/continuation.hpp"
#include "vfit/sim/garment.hpp"
#include "vfit/sim/garment_upsampling.hpp"
#include "vfit/sim/self_intersections.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

using namespace vfit;

int main(int argc, char** argv) {
  vfit::set_blas_threads(1);
  CLI::App app{"Self-intersecting triangle pairs of a continued drape, step by step and where they end up."};
  std::string drapes, id;
  bool self_contact = false, filter = false;
  int every = 5;
  app.add_option("--drapes", drapes, "drape dataset folder (with its reference/ and garment.json)")->required()->check(CLI::ExistingDirectory);
  app.add_option("--body", id, "body id of the dataset's bodies")->required();
  app.add_flag("--self-contact", self_contact, "cloth self-contact (SimOptions::self_contact)");
  app.add_flag("--crossing-filter", filter, "the crossing filter (SimOptions::crossing_filter)");
  app.add_option("--every", every, "print every N-th step of a phase (and its first)")->capture_default_str()->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  try {
    const auto g_json = read_json(std::filesystem::path(drapes) / "garment.json");
    const std::string pattern = g_json.at("pattern").get<std::string>(), size = g_json.at("size").get<std::string>();
    const double edge = g_json.at("edge_length_m").get<double>();
    const std::filesystem::path bodies = g_json.at("bodies").get<std::string>();
    const sim::Garment g = sim::make_garment(pattern, size, edge);
    sim::DrapeOptions opt;  // the datasets' schedule (vfit dataset's defaults)
    const sim::DrapeReference ref = pipeline::dataset_reference(drapes, g, opt);
    opt.sim.self_contact = self_contact;
    opt.sim.crossing_filter = filter;
    std::printf("%s %s, %d welded vertices; reference (%d vertices): %d crossing pairs\n", g.pattern.garment.c_str(), size.c_str(),
                g.welded_vertices(), static_cast<int>(ref.garment.rows()),
                sim::count_self_intersections(TriMesh{ref.garment, ref.continued.welded_faces}));
    const body::BodyDataset manifest = body::read_body_manifest(bodies);
    const body::BodyRecord* rec = nullptr;
    for (const auto& r : manifest.bodies)
      if (r.id == id) rec = &r;
    if (!rec) throw InputError(bodies / "manifest.json", "no body " + id);
    const body::Body b = body::load_dataset_body(bodies, *rec);
    std::string last;
    int k = 0;
    RowMatrixX3d coarse;
    const auto t0 = std::chrono::steady_clock::now();
    double counting = 0;
    const sim::DrapeResult r = sim::drape_from(g, ref, b.skin, opt, [&](const char* phase, const sim::ClothStepper& s) {
      if (last != phase) k = 0;
      if (last != phase || ++k % every == 0) {
        const auto tc = std::chrono::steady_clock::now();
        const int n = sim::count_self_intersections(TriMesh{s.positions(), s.model().faces});
        counting += std::chrono::duration<double>(std::chrono::steady_clock::now() - tc).count();
        std::printf("  %-9s t = %5.2f s: %d crossing pairs\n", phase, s.time(), n);
      }
      if (std::string(phase) != "fine") coarse = s.positions();
      last = phase;
    });
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() - counting;
    if (ref.continued.rest.rows() != g.rest.rows() && coarse.rows() > 0) {
      const auto& c = ref.continued;
      const RowMatrixX3d up = sim::upsample(sim::upsampling_matrix(c, g), c.welding.unweld(coarse));
      std::printf("  carried to the garment's own mesh: %d crossing pairs\n",
                  sim::count_self_intersections(TriMesh{g.welding.weld(up), g.welded_faces}));
    }
    std::map<std::string, int> where;
    for (const auto& [fa, fb] : sim::self_intersecting_pairs(r.garment)) {
      (void)fb;
      const Eigen::RowVector3d c = (r.garment.V.row(r.garment.F(fa, 0)) + r.garment.V.row(r.garment.F(fa, 1)) + r.garment.V.row(r.garment.F(fa, 2))) / 3;
      char key[80];
      std::snprintf(key, sizeof key, "y %.2f x %+.1f z %+.1f", std::round(c(1) * 20) / 20, std::round(c(0) * 10) / 10, std::round(c(2) * 10) / 10);
      ++where[key];
    }
    std::printf("final: %d crossing pairs, %d garment edges through the body, %s, drape %.1f s wall (counting excluded)\n",
                r.self_intersections, r.edges_through, r.converged ? "at rest" : "not at rest", wall);
    for (const auto& [key, n] : where) std::printf("  %3d pairs at %s (m)\n", n, key.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_crossings: %s\n", e.what());
    return 1;
  }
}
