// `vfit bodies`: the 81-body dataset (72 training + 9 test, 27 per size class).
#include "body_output.hpp"
#include "commands.hpp"

#include "vfit/body/body_dataset.hpp"
#include "vfit/core/folder_lock.hpp"
#include "vfit/core/progress.hpp"
#include "vfit/render/renderer.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>

namespace vfit::app {

namespace {
struct BodiesArgs {
  std::string output = "out/bodies";
  std::uint64_t seed = 2026;
  int per_class = 27, test_per_class = 3;
  bool no_sheet = false, quiet = false;
};

void print_summary(const body::BodyDataset& ds) {
  std::printf("\n%-5s %-6s %5s   %-15s %-15s %-15s %-15s\n", "class", "split", "count", "height (cm)", "bust (cm)",
              "waist (cm)", "hips (cm)");
  for (const auto& row : body::kSizeChart)
    for (const char* split : {"train", "test"}) {
      int n = 0;
      double lo[4] = {1e9, 1e9, 1e9, 1e9}, hi[4] = {0, 0, 0, 0};
      for (const auto& b : ds.bodies) {
        if (b.size != row.size || b.split != split) continue;
        ++n;
        const double v[4] = {b.measurements.height, b.measurements.bust, b.measurements.waist, b.measurements.hips};
        for (int k = 0; k < 4; ++k) {
          lo[k] = std::min(lo[k], 100 * v[k]);
          hi[k] = std::max(hi[k], 100 * v[k]);
        }
      }
      std::printf("%-5s %-6s %5d  ", row.name, split, n);
      for (int k = 0; k < 4; ++k)
        if (n > 0)
          std::printf(" %6.1f – %-6.1f", lo[k], hi[k]);
        else
          std::printf(" %-17s", "     —");  // no body in this class and split (17 bytes: "—" is 3)
      std::printf("\n");
    }
  std::printf("%zu bodies from %d candidates (seed %llu)\n", ds.bodies.size(), ds.candidates_drawn,
              static_cast<unsigned long long>(ds.options.seed));
}
}  // namespace

void add_bodies_command(CLI::App& app) {
  auto args = std::make_shared<BodiesArgs>();
  CLI::App* cmd = app.add_subcommand("bodies", "Generate the body dataset: 27 bodies per size class S/M/L, 3 of each held out for testing.");
  cmd->footer(
      "Writes <output>/body_NNN.obj (+ .json sidecars), manifest.json and contact_sheet.png.\n"
      "Classes follow JIS L 4005:2001 by bust girth: S [72, 79.5), M [79.5, 86.5), L [86.5, 94] cm.");
  cmd->add_option("-o,--output", args->output, "output folder")->capture_default_str();
  cmd->add_option("--seed", args->seed, "random seed")->capture_default_str();
  cmd->add_option("--per-class", args->per_class, "bodies per size class")->capture_default_str()->check(in_range(1, 1000));
  cmd->add_option("--test-per-class", args->test_per_class, "test bodies per size class")->capture_default_str()->check(in_range(0, 1000));
  cmd->add_flag("--no-sheet", args->no_sheet, "skip the contact sheet");
  cmd->add_flag("-q,--quiet", args->quiet, "no progress bars");
  cmd->callback([args] {
    const auto& model = body::BodyModel::shipped();
    body::BodyDatasetOptions opt;
    opt.seed = args->seed;
    opt.per_class = args->per_class;
    opt.test_per_class = args->test_per_class;
    body::BodyDataset ds;
    {
      ProgressBar bar("sampling bodies", 3L * opt.per_class, !args->quiet);
      ds = body::generate_body_dataset(opt, model, [&](int, int) { bar.advance(); });
    }
    {
      ProgressBar bar("writing meshes ", static_cast<long>(ds.bodies.size()), !args->quiet);
      const FolderLock lock(args->output, "vfit bodies");
      body::write_body_dataset(ds, args->output, model, [&](int, int) { bar.advance(); });
    }
    print_summary(ds);
    std::printf("wrote %s/manifest.json and %zu meshes\n", args->output.c_str(), ds.bodies.size());
    if (!args->no_sheet) {
      ProgressBar bar("contact sheet  ", static_cast<long>(ds.bodies.size()), !args->quiet);
      std::vector<render::SheetCell> cells;
      for (const auto& r : ds.bodies) {
        render::SheetCell cell;
        cell.images = body_views(model.build(r.params), 220);
        char label[96];
        std::snprintf(label, sizeof label, "%s %s %s  %.0f/%.0f/%.0f", r.id.c_str() + 5, body::to_string(r.size),
                      r.split.c_str(), 100 * r.measurements.bust, 100 * r.measurements.waist, 100 * r.measurements.hips);
        cell.label = label;
        if (r.split == "test") cell.label_color = {200, 30, 30};
        cells.push_back(std::move(cell));
        bar.advance();
      }
      bar.finish();
      const auto sheet = render::contact_sheet(
          cells, 9, "vfit body dataset: front + side, id class split bust/waist/hips cm (test in red)");
      const auto path = std::filesystem::path(args->output) / "contact_sheet.png";
      render::write_png(path, sheet);
      std::printf("wrote %s\n", path.c_str());
    }
  });
}

}  // namespace vfit::app
