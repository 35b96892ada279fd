// Peirce's cantilever on the simulated strip (sim/cantilever.hpp; BS 3356 / ASTM D1388), for the
// shipped fabrics at several edge lengths: the bending length c = (B/(ρg))^(1/3) the fabric's
// parameters imply; the heavy elastica's and the simulated strip's tip at the standard's
// overhang l = 2c (chord angle, tip drop); the bending length the standard's rule measures on the
// simulated strip (the overhang whose chord falls 41.5°, halved) and the rigidity it implies,
// (c_measured / c)³·B; the rigidity implied by the chord at l = 2c (bending_ratio_from_chord),
// mean and standard deviation over nine meshings (width ±1 mm × clamp ±1 mm: the rule remeshes
// the strip at every overhang it tries, so its answer carries that scatter); the static
// solve's iterations and wall time. Figures are printed, never
// asserted (tests/sim/test_cantilever.cpp checks them).
//
//   build/bench/bench_cantilever [--fabrics NAME…] [--edges-mm 4 2] [--width-mm 25] [--json FILE]
#include "vfit/core/atomic_file.hpp"
#include "vfit/sim/cantilever.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

using namespace vfit;
using namespace vfit::sim;

int main(int argc, char** argv) {
  CLI::App app("Peirce's cantilever (BS 3356) on the simulated strip: bending length against the fabric's.");
  std::vector<std::string> fabrics = {"cotton_jersey", "woven_cotton_poly"};
  std::vector<double> edges_mm = {4, 2};
  double width_mm = 25;
  std::string json_path;
  app.add_option("--fabrics", fabrics, "fabric names (data/fabrics) or JSON files")->capture_default_str();
  app.add_option("--edges-mm", edges_mm, "meshing edge lengths, mm")->check(CLI::Range(0.5, 20.0))->capture_default_str();
  app.add_option("--width-mm", width_mm, "strip width, mm")->check(CLI::Range(2.0, 200.0))->capture_default_str();
  app.add_option("--json", json_path, "also write the figures as JSON");
  CLI11_PARSE(app, argc, argv);
  try {
    nlohmann::json rows = nlohmann::json::array();
    std::printf("| fabric | B N·m | ρ kg/m² | c = (B/ρg)^⅓ mm | edge mm | vertices | chord at l = 2c: elastica / strip ° | tip drop at 2c: elastica / strip mm | c measured (41.5° rule) mm | B implied / B | B from the chord at 2c / B, 9 meshings: mean ± sd | Newton iterations | wall s |\n"
                "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (const std::string& name : fabrics) {
      const Fabric fab = load_fabric(name);
      const double c = bending_length(fab);
      const ElasticaTip e = heavy_elastica(2.0);
      for (double edge_mm : edges_mm) {
        CantileverOptions o;
        o.edge = edge_mm / 1000;
        o.width = width_mm / 1000;
        o.overhang = 2 * c;
        const auto t0 = std::chrono::steady_clock::now();
        const CantileverResult s = cantilever(fab, o);
        const double measured = peirce_overhang(fab, o) / 2;
        const double implied = std::pow(measured / c, 3);
        double sum = 0, sum2 = 0;
        int meshings = 0;
        for (double dw : {-0.001, 0.0, 0.001})
          for (double dc : {-0.001, 0.0, 0.001}) {
            CantileverOptions m = o;
            m.width += dw;
            m.clamp += dc;
            const double r = bending_ratio_from_chord(cantilever(fab, m).chord_angle);
            sum += r;
            sum2 += r * r;
            ++meshings;
          }
        const double chord_mean = sum / meshings, chord_sd = std::sqrt(std::max(0.0, sum2 / meshings - chord_mean * chord_mean));
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::printf("| %s | %.2g | %.3g | %.1f | %.1f | %d | %.1f / %.1f | %.1f / %.1f | %.1f | %.2f | %.2f ± %.2f | %d%s | %.1f |\n", fab.name.c_str(),
                    fab.bending, fab.density, 1000 * c, edge_mm, s.vertices, e.chord_angle() * 180 / M_PI, s.chord_angle * 180 / M_PI,
                    -1000 * c * e.y, -1000 * s.tip_up, 1000 * measured, implied, chord_mean, chord_sd, s.iterations,
                    s.converged ? "" : " (not converged)", wall);
        std::fflush(stdout);
        rows.push_back({{"fabric", fab.name}, {"bending_N_m", fab.bending}, {"density_kg_per_m2", fab.density},
                        {"bending_length_m", c}, {"edge_m", o.edge}, {"width_m", o.width}, {"vertices", s.vertices},
                        {"elastica_chord_deg_at_2c", e.chord_angle() * 180 / M_PI}, {"strip_chord_deg_at_2c", s.chord_angle * 180 / M_PI},
                        {"elastica_tip_drop_m_at_2c", -c * e.y}, {"strip_tip_drop_m_at_2c", -s.tip_up},
                        {"measured_bending_length_m", measured}, {"implied_bending_ratio", implied},
                        {"chord_bending_ratio_mean", chord_mean}, {"chord_bending_ratio_sd", chord_sd}, {"chord_meshings", meshings},
                        {"iterations", s.iterations}, {"converged", s.converged}, {"wall_s", wall}});
      }
    }
    if (!json_path.empty()) write_text_atomic(json_path, rows.dump(1) + "\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_cantilever: %s\n", e.what());
    return 1;
  }
  return 0;
}
