// `vfit pattern`: check, mesh, draw and export sewing patterns.
#include "commands.hpp"

#include "vfit/core/atomic_file.hpp"
#include "vfit/core/mesh_io.hpp"
#include "vfit/core/sidecar.hpp"
#include "vfit/patterns/panel_mesh.hpp"
#include "vfit/patterns/pattern.hpp"
#include "vfit/patterns/pattern_svg.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

namespace vfit::app {

namespace {
struct PatternArgs {
  std::string file, size, output;
  double edge_cm = 0, min_angle = 25;
};

std::vector<std::string> sizes_of(const PatternArgs& a) {
  return a.size.empty() ? patterns::pattern_sizes(a.file) : std::vector<std::string>{a.size};
}
}  // namespace

void add_pattern_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("pattern", "Check, mesh, draw and export 2D sewing patterns.");
  cmd->require_subcommand(1);
  cmd->footer("Pattern files: patterns/tshirt.json, patterns/dress.json (format: patterns/FORMAT.md).");

  auto check_args = std::make_shared<PatternArgs>();
  CLI::App* check = cmd->add_subcommand("check", "Validate a pattern file (every size, or --size) and print a summary.");
  check->add_option("FILE", check_args->file, "pattern file")->required();
  check->add_option("--size", check_args->size, "only this size");
  check->callback([a = check_args] {
    for (const auto& s : sizes_of(*a)) {
      const auto pat = patterns::load_pattern(a->file, s);
      double area = 0, worst = 0;
      for (const auto& p : pat.panels) area += p.area();
      for (const auto& seam : pat.seams) {
        const auto& pa = pat.panels[pat.panel_index(seam.panel_a)];
        const auto& pb = pat.panels[pat.panel_index(seam.panel_b)];
        worst = std::max(worst, std::abs(pa.edges[pa.edge_index(seam.edge_a)].length() -
                                         pb.edges[pb.edge_index(seam.edge_b)].length()));
      }
      std::printf("%s size %-3s ok: %zu panels, %zu seams, fabric area %.0f cm², largest seam mismatch %.2f mm\n",
                  pat.garment.c_str(), s.c_str(), pat.panels.size(), pat.seams.size(), area * 1e4, worst * 1e3);
    }
  });

  auto mesh_args = std::make_shared<PatternArgs>();
  CLI::App* mesh = cmd->add_subcommand("mesh", "Triangulate the panels of one size and write them laid out flat.");
  mesh->add_option("FILE", mesh_args->file, "pattern file")->required();
  mesh->add_option("--size", mesh_args->size, "size to mesh (default: the file's default size)");
  mesh->add_option("-o,--output", mesh_args->output, "flat mesh (.obj, .ply, .glb), metres, z = 0")->required();
  mesh->add_option("--edge-cm", mesh_args->edge_cm, "target edge length in cm (default: the file's resolution)")
      ->check(in_range(0.1, 20.0));
  mesh->add_option("--min-angle", mesh_args->min_angle, "minimum triangle angle, degrees")->capture_default_str()
      ->check(in_range(5.0, 30.0));
  mesh->callback([a = mesh_args] {
    refuse_overwrite("-o", a->output, {a->file});
    const std::string size = a->size.empty() ? patterns::default_size(a->file) : a->size;
    const auto pat = patterns::load_pattern(a->file, size);
    patterns::MeshOptions opt;
    opt.edge_length = a->edge_cm / 100.0;
    opt.min_angle_deg = a->min_angle;
    const auto t0 = std::chrono::steady_clock::now();
    const auto meshed = patterns::mesh_pattern(pat, opt);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto q = meshed.quality(a->min_angle);
    for (const auto& p : meshed.panels)
      std::printf("  %-10s %6ld vertices %6ld triangles\n", p.panel.c_str(), static_cast<long>(p.X.rows()),
                  static_cast<long>(p.F.rows()));
    std::printf("%s %s: %d vertices, %d triangles, %zu stitches; min angle %.1f°, mean min angle %.1f°, "
                "%.3f%% below %.0f°; edge mean %.2f cm, max %.2f cm; %.2f s, %d round(s)\n",
                pat.garment.c_str(), size.c_str(), q.vertices, q.triangles, meshed.stitches.size(), q.min_angle_deg,
                q.mean_min_angle_deg, 100 * q.below_bound_fraction, a->min_angle, 100 * q.mean_edge, 100 * q.max_edge, secs,
                meshed.rounds);
    write_mesh(a->output, meshed.flat_layout());
    write_sidecar(a->output, {{"pattern", a->file},
                              {"size", size},
                              {"edge_length_cm", 100 * (opt.edge_length > 0 ? opt.edge_length : pat.edge_length)},
                              {"min_angle_deg", a->min_angle},
                              {"vertices", q.vertices},
                              {"triangles", q.triangles},
                              {"stitches", meshed.stitches.size()},
                              {"quality", {{"min_angle_deg", q.min_angle_deg}, {"mean_min_angle_deg", q.mean_min_angle_deg}}}});
    std::printf("wrote %s\n", a->output.c_str());
  });

  auto svg_args = std::make_shared<PatternArgs>();
  CLI::App* svg = cmd->add_subcommand("svg", "Draw every size as a grading nest, seams in matching colours.");
  svg->add_option("FILE", svg_args->file, "pattern file")->required();
  svg->add_option("--size", svg_args->size, "size drawn bold with edge names (default: the file's default)");
  svg->add_option("-o,--output", svg_args->output, "SVG file")->required();
  svg->callback([a = svg_args] {
    refuse_overwrite("-o", a->output, {a->file});
    write_text_atomic(a->output, patterns::pattern_svg(a->file, a->size));
    std::printf("wrote %s\n", a->output.c_str());
  });

  auto exp_args = std::make_shared<PatternArgs>();
  CLI::App* exp = cmd->add_subcommand("export", "Write one size as a standalone pattern file.");
  exp->add_option("FILE", exp_args->file, "pattern file")->required();
  exp->add_option("--size", exp_args->size, "size to export")->required();
  exp->add_option("-o,--output", exp_args->output, "output pattern file (.json)")->required();
  exp->callback([a = exp_args] {
    refuse_overwrite("-o", a->output, {a->file});
    write_text_atomic(a->output, patterns::export_size(a->file, a->size));
    std::printf("wrote %s\n", a->output.c_str());
  });
}

}  // namespace vfit::app
