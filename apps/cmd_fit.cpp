// `vfit fit`: how every size of a garment fits a body, from the learned rules, and which size to buy.
#include "commands.hpp"

#include "body_output.hpp"

#include "vfit/body/body_fit.hpp"
#include "vfit/core/folder_lock.hpp"
#include "vfit/core/atomic_file.hpp"
#include "vfit/core/error.hpp"
#include "vfit/core/mesh_io.hpp"
#include "vfit/core/sidecar.hpp"
#include "vfit/core/timer.hpp"
#include "vfit/pipeline/fit_sizes.hpp"
#include "vfit/render/renderer.hpp"

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>

namespace vfit::app {

namespace {

render::Image fit_image(const TriMesh& body, const TriMesh& garment, const fit::FitMap& m, const std::vector<render::Rgb>& rgb,
                        const std::string& title) {
  render::RenderOptions ro;
  ro.width = 360;
  ro.height = 640;
  render::RenderItem b{&body, {222, 190, 170}, {}};
  render::RenderItem g{&garment, {0, 0, 0}, rgb};
  const auto [lo, hi] = bounding_box(body.V);
  ro.box_min = lo;
  ro.box_max = hi;
  const render::Image bar = render::colour_bar(ro.height - 40, m.vmax, std::string(m.name) + " " + m.unit);
  render::Image img(2 * ro.width + bar.width + 10, ro.height + 30);
  render::draw_text(img, 8, 6, title, {0, 0, 0}, 2);
  ro.view = render::View::Front;
  render::blit(img, render::render({b, g}, ro), 0, 30);
  ro.view = render::View::Side;
  render::blit(img, render::render({b, g}, ro), ro.width, 30);
  render::blit(img, bar, 2 * ro.width + 5, 60);
  return img;
}

}  // namespace

void add_fit_command(CLI::App& app) {
  struct Args {
    std::string rules, garment, pattern, body, output, map = "stretch", thresholds;
    MeasurementOptions m;
    bool no_refine = false, no_render = false, quiet = false;
    refine::RefineOptions refine;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("fit", "Fit report of every size of a garment on a body, and the size to buy.");
  cmd->footer(
      "Examples:\n"
      "  vfit fit --rules out/table1/rules --garment tshirt --height 1.60 --bust 84 --waist 66 --hips 92 -o out/fit\n"
      "  vfit fit --rules out/table1/rules --garment dress --body out/bodies/body_038.obj -o out/fit-038\n"
      "Needs DIR/<garment>-<size>.rule for every size of the pattern (the main job trains them all).\n"
      "Writes fit.json, fit.md, and per size fit_<size>.png (front and side, the map on the garment, a colour bar)\n"
      "and fit_<size>.glb (the garment with the map as vertex colours). Thresholds: data/fit/thresholds.json.");
  cmd->add_option("--rules", a->rules, "folder of rules (from vfit train / the main job)")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--garment", a->garment, "garment name (its pattern is patterns/<garment>.json)")->required();
  cmd->add_option("--pattern", a->pattern, "the pattern file the rules were trained on (default: the shipped one)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--body", a->body, "body mesh from vfit body / vfit bodies (with its sidecar)")->check(CLI::ExistingFile);
  add_measurement_options(*cmd, a->m, "body height in metres, instead of --body");
  cmd->add_option("-o,--output", a->output, "output folder")->required();
  cmd->add_option("--map", a->map, "map drawn on the garment")->capture_default_str()->check(CLI::IsMember({"stretch", "pressure", "ease"}));
  cmd->add_option("--thresholds", a->thresholds, "label thresholds (default data/fit/thresholds.json)")->check(CLI::ExistingFile);
  cmd->add_flag("--no-refine", a->no_refine, "skip the interpenetration removal");
  cmd->add_flag("--no-render", a->no_render, "write fit.json and fit.md only (no PNG, no GLB)");
  cmd->add_flag("-q,--quiet", a->quiet, "print only the recommendation");
  add_refine_options(*cmd, a->refine);
  cmd->callback([a] {
    const bool by_measure = a->m.given();
    if (by_measure == !a->body.empty()) throw CLI::ValidationError("body", "give either --body or measurements (--height --bust …)");
    const std::filesystem::path out = a->output;
    if (std::filesystem::exists(out) && !std::filesystem::is_directory(out)) throw InputError(out, "-o must be a folder, not a file");
    refuse_overwrite_in("-o", a->output, a->rules);
    const auto rules = pipeline::load_size_rules(a->rules, a->garment, a->pattern);
    const auto thresholds = fit::load_thresholds(a->thresholds);

    body::Body body;
    std::optional<body::Measurements> achieved;
    nlohmann::json side = {{"rules", a->rules}, {"garment", a->garment}, {"seed", nullptr}};
    double body_fit_s = 0;
    if (by_measure) {
      const body::FitTargets t = a->m.targets();
      const auto t0 = std::chrono::steady_clock::now();
      auto f = body::fit_body(t);
      body = std::move(f.body);
      achieved = f.achieved;
      body_fit_s = seconds_since(t0);
      side["requested_cm"] = {{"height", a->m.height ? *a->m.height * 100 : -1}, {"bust", a->m.bust.value_or(-1)},
                              {"waist", a->m.waist.value_or(-1)}, {"hips", a->m.hips.value_or(-1)}};
    } else {
      body = body::read_body(a->body);
      side["body"] = a->body;
    }
    pipeline::FitSizesOptions fo;
    fo.refine = !a->no_refine;
    fo.refine_options = a->refine;
    std::vector<TriMesh> garments;
    pipeline::SizeFitter fitter(rules, thresholds, fo);
    const auto t0 = std::chrono::steady_clock::now();
    const fit::FitReport rep = fitter.report(body, achieved ? &*achieved : nullptr, &garments);
    const double report_s = seconds_since(t0);

    // Everything is computed before the first file is written.
    nlohmann::json j = fit::to_json(rep);
    j["time_s"] = {{"report", report_s}, {"body_from_measurements", body_fit_s}};
    const std::string md = fit::to_markdown(rep);
    std::vector<render::Image> images;
    std::vector<RowMatrixX3d> colours;
    if (!a->no_render)
      for (size_t i = 0; i < rep.sizes.size(); ++i) {
        const fit::FitMap m = fit::fit_map(rep.sizes[i], a->map);
        const auto rgb = render::colormap(m.values->cwiseMax(0.0), m.vmax);
        images.push_back(fit_image(body.skin, garments[i], m, rgb,
                                   a->garment + " " + rep.sizes[i].size + (rep.sizes[i].size == rep.recommended.size ? " (recommended)" : "")));
        RowMatrixX3d c(rgb.size(), 3);
        for (size_t k = 0; k < rgb.size(); ++k) c.row(k) << rgb[k].r / 255.0, rgb[k].g / 255.0, rgb[k].b / 255.0;
        colours.push_back(std::move(c));
      }
    ensure_parent_dir(out / "fit.json");  // created only now: a refused request leaves no folder behind
    const FolderLock lock(out, "vfit fit");
    write_text_atomic(out / "fit.json", j.dump(1) + "\n");
    side["map"] = a->map;
    side["refine"] = !a->no_refine;
    write_sidecar(out / "fit.json", side);
    write_text_atomic(out / "fit.md", md);
    for (size_t i = 0; i < images.size(); ++i) {
      const std::string stem = "fit_" + rep.sizes[i].size;
      render::write_png(out / (stem + ".png"), images[i]);
      write_mesh(out / (stem + ".glb"), garments[i], colours[i]);
    }
    if (!a->quiet) {
      std::printf("%s", md.c_str());
      std::printf("\nreport of %zu sizes in %.1f ms (body from measurements: %.0f ms); wrote %s/fit.json, fit.md%s\n",
                  rep.sizes.size(), 1000 * report_s, 1000 * body_fit_s, a->output.c_str(),
                  a->no_render ? "" : ", fit_<size>.png, fit_<size>.glb");
    } else {
      std::printf("%s, recommended %s (%s)\n", a->garment.c_str(), rep.recommended.size.c_str(), rep.recommended.reason.c_str());
    }
  });
}

}  // namespace vfit::app
