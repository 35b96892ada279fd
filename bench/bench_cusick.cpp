// The Cusick drape test (ISO 9073-9 / BS 5058; sim/scenes/cusick_*.json: a 30 cm specimen on an
// 18 cm support disc, clamped by an 18 cm top disc) at several mesh resolutions: for each fabric
// and edge length, the drape coefficient (sim/drape_coefficient.hpp: the vertical shadow
// rasterised at 1 mm), the folds (nodes), the largest spring strain, whether the specimen came to
// rest, and the wall time (one thread). Issue 13 asks DC resolution-independent within ±0.03 from
// 6 mm to 4 mm edges; the bench prints each fabric's spread over that range. Figures are
// printed, never asserted (the scenes' own 12 mm runs are checked by tests/sim/test_cusick.cpp).
//
//   build/bench/bench_cusick [--edges-mm 12 6 5 4] [--scene FILE ...] [--json FILE]
#include "vfit/core/blas_threads.hpp"
#include "vfit/core/sidecar.hpp"
#include "vfit/sim/drape_coefficient.hpp"
#include "vfit/sim/scene.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>

using namespace vfit;
using namespace vfit::sim;

int main(int argc, char** argv) {
  set_blas_threads(1);
  CLI::App app("Cusick drape test at several mesh resolutions: drape coefficient, nodes, strain, time.");
  std::vector<std::string> scenes = {VFIT_SOURCE_DIR "/sim/scenes/cusick_knit.json", VFIT_SOURCE_DIR "/sim/scenes/cusick_knit_jamming.json",
                                     VFIT_SOURCE_DIR "/sim/scenes/cusick_woven.json"};
  std::vector<double> edges_mm = {12, 6, 5, 4};
  std::string json_out;
  app.add_option("--scene", scenes, "Cusick scene files (their cloth's edge_length is replaced)")->capture_default_str();
  app.add_option("--edges-mm", edges_mm, "cloth edge lengths, mm")->check(CLI::Range(2.0, 50.0))->capture_default_str();
  app.add_option("--json", json_out, "write the figures here too");
  CLI11_PARSE(app, argc, argv);
  try {
    nlohmann::json rows = nlohmann::json::array();
    std::printf("| scene | edge mm | vertices | DC %% | nodes | max strain %% | steps | simulated s | at rest | wall s |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
    std::map<std::string, std::pair<double, double>> spread;  // DC over 4–6 mm: min, max
    for (const std::string& file : scenes) {
      const nlohmann::json doc = read_json(file);
      const std::string name = std::filesystem::path(file).stem().string();
      for (double e : edges_mm) {
        nlohmann::json d = doc;
        d["cloth"]["edge_length"] = e / 1000;
        const Scene s = scene_from_json(d, file);
        const auto t0 = std::chrono::steady_clock::now();
        const auto sim_ptr = make_simulator(s);
        ClothSimulator& sim = *sim_ptr;
        const RunStats stats = run_to_rest(sim, run_rule(s));
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const TriMesh cloth{sim.positions(), s.faces};
        const double dc = drape_coefficient(cloth);
        const int nodes = drape_nodes(cloth);
        const double strain = sim.strain().first;
        std::printf("| %s | %.0f | %lld | %.1f | %d | %.2f | %d | %.2f | %s | %.1f |\n", name.c_str(), e,
                    static_cast<long long>(s.rest.rows()), 100 * dc, nodes, 100 * strain, stats.steps, stats.simulated_time,
                    stats.converged ? "yes" : "no", wall);
        std::fflush(stdout);
        if (e >= 4 - 1e-9 && e <= 6 + 1e-9) {
          auto [it, added] = spread.try_emplace(name, dc, dc);
          if (!added) it->second = {std::min(it->second.first, dc), std::max(it->second.second, dc)};
        }
        rows.push_back({{"scene", name}, {"edge_mm", e}, {"vertices", s.rest.rows()}, {"drape_coefficient", dc},
                        {"nodes", nodes}, {"max_strain", strain}, {"steps", stats.steps},
                        {"simulated_s", stats.simulated_time}, {"at_rest", stats.converged}, {"wall_s", wall}});
      }
    }
    nlohmann::json spreads = nlohmann::json::object();
    for (const auto& [name, mm] : spread) {
      std::printf("%s: DC from 6 to 4 mm edges spans %.1f – %.1f %% (%.3f; issue 13 asks within ±0.03)\n", name.c_str(),
                  100 * mm.first, 100 * mm.second, mm.second - mm.first);
      spreads[name] = {{"min", mm.first}, {"max", mm.second}};
    }
    if (!json_out.empty()) write_json_atomic(json_out, {{"runs", rows}, {"dc_4_to_6_mm", spreads}});
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_cusick: %s\n", e.what());
    return 1;
  }
  return 0;
}
