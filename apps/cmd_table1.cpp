// `vfit table1`: Table 1 and Figure 3 of the original study from trained rules and their drapes.
#include "commands.hpp"

#include "vfit/body/body_model.hpp"
#include "vfit/core/folder_lock.hpp"
#include "vfit/core/atomic_file.hpp"
#include "vfit/core/error.hpp"
#include "vfit/core/paths.hpp"
#include "vfit/core/progress.hpp"
#include "vfit/core/sidecar.hpp"
#include "vfit/learn/rule.hpp"
#include "vfit/pipeline/evaluate.hpp"
#include "vfit/pipeline/metrics.hpp"
#include "vfit/pipeline/table1.hpp"
#include "vfit/render/renderer.hpp"

#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

namespace fs = std::filesystem;

namespace vfit::app {

namespace {

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

using Entry = pipeline::Table1Entry;

void write_figures(const std::vector<Entry>& main, const fs::path& dir, std::vector<std::string>& written) {
  // Figure 3: 6 test bodies (two per class where possible): body, learned T-shirt, learned dress.
  const RowMatrixX3i& BF = body::BodyModel::shipped().faces();
  std::vector<std::string> ids;
  std::map<std::string, int> per_class;
  for (int i : main[0].data.rows_of("test")) {
    const auto& r = main[0].data.rows[i];
    bool in_all = true;
    for (const auto& e : main) {
      bool found = false;
      for (int k : e.data.rows_of("test")) found |= e.data.rows[k].id == r.id;
      in_all &= found;
    }
    if (in_all && per_class[r.size_class] < 2 && ids.size() < 6) {
      ids.push_back(r.id);
      ++per_class[r.size_class];
    }
  }
  std::vector<refine::Refiner> refiners;  // one per rule: the analysis is per garment, not per body
  for (const auto& e : main) refiners.emplace_back(e.rule.garment_faces, BF);
  std::vector<render::SheetCell> cells;
  for (const auto& id : ids) {
    render::SheetCell cell;
    std::string cls;
    for (size_t m = 0; m < main.size(); ++m) {
      const auto& e = main[m];
      for (int k : e.data.rows_of("test")) {
        if (e.data.rows[k].id != id) continue;
        cls = e.data.rows[k].size_class;
        const TriMesh body{e.data.body(k), BF};
        if (cell.images.empty()) cell.images.push_back(render::body_view(body, nullptr, {}, 180, 330));
        const TriMesh g{refiners[m].refine(body.V, e.rule.predict(body.V)).garment, e.rule.garment_faces};
        cell.images.push_back(render::body_view(body, &g, {}, 180, 330));
      }
    }
    cell.label = id + " (" + cls + "): body, learned " + main[0].label + (main.size() > 1 ? ", learned " + main[1].label : "");
    cells.push_back(std::move(cell));
  }
  if (!cells.empty()) {
    render::write_png(dir / "figure3.png", render::contact_sheet(cells, 2, "Figure 3: learned garments on test bodies (refined)"));
    written.push_back((dir / "figure3.png").string());
  }
  // Learned vs PBS on one body, with the per-vertex error as a colour map (0–20 mm).
  for (size_t m = 0; m < main.size(); ++m) {
    const auto& e = main[m];
    const auto test = e.data.rows_of("test");
    if (test.empty()) continue;
    const int k = test[test.size() / 2];
    const TriMesh body{e.data.body(k), BF};
    const TriMesh learned{refiners[m].refine(body.V, e.rule.predict(body.V)).garment, e.rule.garment_faces};
    const TriMesh pbs{e.data.drape(k), e.rule.garment_faces};
    Eigen::VectorXd err = (learned.V - pbs.V).rowwise().norm();
    const auto colors = render::colormap(err, 0.02);
    std::vector<render::SheetCell> c(1);
    c[0].images = {render::body_view(body, &pbs, {}, 260, 480), render::body_view(body, &learned, {}, 260, 480), render::body_view(body, &learned, colors, 260, 480),
                   render::body_view(body, &learned, colors, 260, 480, render::View::Side)};
    c[0].label = e.data.rows[k].id + ": PBS | learned | error front | error side (blue 0 mm - red >= 20 mm; mean " +
                 fmt("%.1f", 1000 * err.mean()) + " mm)";
    const fs::path f = dir / ("error_map_" + e.rule.garment + "-" + e.rule.size + ".png");
    render::write_png(f, render::contact_sheet(c, 1, "Learned vs PBS, " + e.label));
    written.push_back(f.string());
  }
}

}  // namespace

void add_table1_command(CLI::App& app) {
  struct Args {
    std::vector<std::string> rules, drapes, noise;
    std::string output = "out/table1";
    int repeats = 21;
    int full_res_repeats = 5;
    bool no_figures = false, no_full_res = false;
    refine::RefineOptions refine;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("table1", "Evaluate rules on their test bodies: Table 1 (times, errors) and Figure 3.");
  cmd->footer(
      "Example: vfit table1 --rule rules/tshirt-XL.rule --drapes out/drapes/tshirt-XL \\\n"
      "                     --rule rules/dress-M.rule --drapes out/drapes/dress-M -o out/table1\n"
      "The first two rules form the main table (as in the original: XL T-shirt and M dress); any further ones form\n"
      "the extended table. Writes table1.md, table1.json, figure3.png and error_map_*.png. bench/table1.sh runs the\n"
      "whole pipeline up to this.");
  cmd->add_option("--rule", a->rules, "rule files (from vfit train), in pairs with --drapes")->required();
  cmd->add_option("--drapes", a->drapes, "drape dataset folder of each rule")->required();
  cmd->add_option("-o,--output", a->output, "output folder")->capture_default_str();
  cmd->add_option("--repeats", a->repeats, "timing repeats per body (median)")->capture_default_str()->check(in_range(1, 10000));
  cmd->add_option("--full-res-repeats", a->full_res_repeats,
                  "timing repeats per body of the rules carried to full resolution (median; each refinement there takes "
                  "~50-80 ms)")
      ->capture_default_str()
      ->check(in_range(1, 10000));
  cmd->add_option("--noise-floor", a->noise,
                  "PBS repeatability figures (bench_sensitivity --json) of the main rules, for the noise-floor row")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--no-figures", a->no_figures, "skip the renders");
  cmd->add_flag("--no-full-res", a->no_full_res, "skip the timings of the main rules carried to the patterns' own resolution");
  add_refine_options(*cmd, a->refine);
  cmd->callback([a] {
    if (a->rules.size() != a->drapes.size()) throw CLI::ValidationError("--rule/--drapes", "give one --drapes per --rule");
    const FolderLock lock(a->output, "vfit table1");  // one evaluation per output folder at a time
    pipeline::Table1Options topt;
    topt.evaluate.repeats = a->repeats;
    topt.evaluate.refine = a->refine;
    topt.full_res_repeats = a->full_res_repeats;
    topt.full_res = !a->no_full_res;
    std::vector<std::pair<fs::path, fs::path>> pairs;
    for (size_t i = 0; i < a->rules.size(); ++i) pairs.emplace_back(a->rules[i], a->drapes[i]);
    ProgressBar bar("evaluating", static_cast<long>(a->rules.size()));
    const pipeline::Table1 table = pipeline::table1(pairs, topt, [&](const std::string& label) { bar.advance(1, label); });
    bar.finish();
    const std::vector<Entry>& entries = table.entries;
    using BE = pipeline::BodyEvaluation;
    std::ostringstream md;
    nlohmann::json js;
#ifdef NDEBUG
    const char* build = "Release";
#else
    const char* build = "Debug";
#endif
    js["machine"] = {{"cpu", cpu_model()}, {"build", build}, {"threads", 1}, {"vfit_version", version_string()}};
    md << "# Table 1, reproduced\n\nMachine: " << cpu_model() << ", one thread, " << build << " build, vfit " << version_string()
       << ". Times are medians over " << a->repeats << " runs per test body (the full-resolution rows over "
       << a->full_res_repeats << "), then the mean over test bodies; errors are "
       << "means over the test bodies (after refinement).\n\n";
    const size_t nmain = std::min<size_t>(2, entries.size());
    md << "| | ";
    for (size_t i = 0; i < nmain; ++i) md << entries[i].label << " (vfit) | " << entries[i].label << " (original) | ";
    md << "\n|---|";
    for (size_t i = 0; i < nmain; ++i) md << "---|---|";
    md << "\n";
    auto row = [&](const std::string& name, auto value, int col) {
      md << "| " << name << " | ";
      for (size_t i = 0; i < nmain; ++i) {
        const auto& e = entries[i];
        // The original's figure for this garment size (data/table1/original.json), "-" where it has none.
        std::string original;
        if (col >= 0) {
          original = "-";
          if (e.original) {
            const double v[4] = {e.original->predict_time_s, e.original->refine_time_s, e.original->position_error_mm,
                                 e.original->shape_error_mm};
            original = fmt(col < 2 ? "%.3f" : "%.2f", v[col]);
          }
        }
        md << value(e) << " | " << original << " | ";
      }
      md << "\n";
    };
    row("garment vertices", [](const Entry& e) { return std::to_string(e.eval.vertices); }, -1);
    row("test bodies", [](const Entry& e) { return std::to_string(e.eval.bodies.size()); }, -1);
    row("garment prediction, s (cold: a new body each call)", [](const Entry& e) { return fmt("%.5f", e.eval.mean(&BE::predict_cold_time)); }, 0);
    row("penetration removal, s (cold: a new body each call)", [](const Entry& e) { return fmt("%.5f", e.eval.mean(&BE::refine_cold_time)); }, 1);
    row("position error, mm", [](const Entry& e) { return fmt("%.2f", 1000 * e.eval.mean(&BE::position_error)); }, 2);
    row("shape error, mm", [](const Entry& e) { return fmt("%.2f", 1000 * e.eval.mean(&BE::shape_error)); }, 3);
    for (const char* c : {"S", "M", "L"}) {
      row(std::string("position / shape error, class ") + c + ", mm", [c](const Entry& e) {
        return fmt("%.2f", 1000 * e.eval.mean(&BE::position_error, c)) + " / " + fmt("%.2f", 1000 * e.eval.mean(&BE::shape_error, c));
      }, -1);
    }
    row("before refinement: position / shape error, mm", [](const Entry& e) {
      return fmt("%.2f", 1000 * e.eval.mean(&BE::position_error_raw)) + " / " + fmt("%.2f", 1000 * e.eval.mean(&BE::shape_error_raw));
    }, -1);
    // "PBS / learned / refined" counts summed over the test bodies.
    auto sums = [](const Entry& e, int BE::*pbs, int BE::*learned, int BE::*refined) {
      int p = 0, b = 0, r = 0;
      for (const auto& x : e.eval.bodies) {
        p += x.*pbs;
        b += x.*learned;
        r += x.*refined;
      }
      return std::to_string(p) + " / " + std::to_string(b) + " / " + std::to_string(r);
    };
    row("vertices inside the body: PBS / learned / refined (sum)",
        [sums](const Entry& e) { return sums(e, &BE::inside_pbs, &BE::inside_before, &BE::inside_after); }, -1);
    row("garment edges through the body: PBS / learned / refined (sum)",
        [sums](const Entry& e) { return sums(e, &BE::edges_pbs, &BE::edges_before, &BE::edges_after); }, -1);
    row("self-intersecting garment triangle pairs: PBS / learned / refined (sum)",
        [sums](const Entry& e) { return sums(e, &BE::self_pbs, &BE::self_before, &BE::self_after); }, -1);
    row("after the untangler (sim/untangle.hpp) on the refined garment: self-intersecting pairs / edges through the body (sum), shape error mm, its time s", [](const Entry& e) {
      int self = 0, edges = 0;
      for (const auto& x : e.eval.bodies) {
        self += x.self_untangled;
        edges += x.edges_untangled;
      }
      return std::to_string(self) + " / " + std::to_string(edges) + ", " + fmt("%.2f", 1000 * e.eval.mean(&BE::shape_error_untangled)) + ", " +
             fmt("%.4f", e.eval.mean(&BE::untangle_time));
    }, -1);
    row("warm (the same body repeated): prediction / penetration removal, s", [](const Entry& e) {
      return fmt("%.5f", e.eval.mean(&BE::predict_time)) + " / " + fmt("%.5f", e.eval.mean(&BE::refine_time));
    }, -1);
    row("at the pattern's own resolution (rule carried over): vertices", [](const Entry& e) {
      return e.full ? std::to_string(e.full->vertices) : std::string("-");
    }, -1);
    row("  garment prediction, s", [](const Entry& e) { return e.full ? fmt("%.5f", e.full->predict_time) : std::string("-"); }, 0);
    row("  penetration removal (two-level), s", [](const Entry& e) { return e.full ? fmt("%.5f", e.full->refine_time) : std::string("-"); }, 1);
    row("  vertices inside the body: learned / refined (sum)", [](const Entry& e) {
      return e.full ? std::to_string(e.full->inside_before) + " / " + std::to_string(e.full->inside_after) : std::string("-");
    }, -1);
    row("  garment edges through the body: learned / refined (sum)", [](const Entry& e) {
      return e.full ? std::to_string(e.full->edges_before) + " / " + std::to_string(e.full->edges_after) : std::string("-");
    }, -1);
    row("  self-intersecting garment triangle pairs: learned / refined (sum)", [](const Entry& e) {
      return e.full ? std::to_string(e.full->self_before) + " / " + std::to_string(e.full->self_after) : std::string("-");
    }, -1);
    row("  after the untangler: self-intersecting pairs (sum) / its time, s", [](const Entry& e) {
      return e.full ? std::to_string(e.full->self_untangled) + " / " + fmt("%.4f", e.full->untangle_time) : std::string("-");
    }, -1);
    row("PBS drape (vfit sim), s per body", [](const Entry& e) { return fmt("%.1f", e.eval.mean(&BE::pbs_time)); }, -1);
    // The noise floor: how much the PBS drape itself moves under tiny body changes.
    std::vector<nlohmann::json> noise;
    for (const auto& f : a->noise) noise.push_back(read_json(f));
    auto noise_of = [&](const Entry& e) -> const nlohmann::json* {
      for (const auto& n : noise)
        if (n.value("garment", std::string()) == e.rule.garment && n.value("size", std::string()) == e.rule.size &&
            n.contains("all"))
          return &n["all"];
      return nullptr;
    };
    if (!noise.empty()) {
      for (const char* v : {"x + 0.5 mm", "weight + 0.005"})
        row(std::string("PBS repeatability (noise floor), body ") + v + ": mean / max garment change, mm", [&](const Entry& e) {
          const nlohmann::json* n = noise_of(e);
          if (!n || !n->contains(v)) return std::string("-");
          return fmt("%.2f", (*n)[v].value("mean_mm", 0.0)) + " / " + fmt("%.1f", (*n)[v].value("max_mm", 0.0));
        }, -1);
      js["noise_floor"] = noise;
    }
    row("speed-up of prediction + refinement over PBS", [](const Entry& e) {
      return fmt("%.0f×", e.eval.mean(&BE::pbs_time) / (e.eval.mean(&BE::predict_cold_time) + e.eval.mean(&BE::refine_cold_time)));
    }, -1);
    // Learning-stage baselines from the rules' fit reports.
    md << "\n## Learning stage: test-body errors of the rule and its baselines (before refinement)\n\n"
          "| rule | training drapes | body PCA explained | garment PCA explained | H, λ | method | shape error mm | position error mm |\n"
          "|---|---|---|---|---|---|---|---|\n";
    for (const auto& e : entries) {
      if (e.train.is_null() || !e.train.contains("methods")) continue;
      for (const char* m : {"mlp", "ridge", "nearest", "mean", "pca_floor"}) {
        if (!e.train["methods"].contains(m)) continue;
        const auto& mj = e.train["methods"][m];
        md << "| " << e.label << " | " << e.train.value("n_train", 0) << " | " << fmt("%.2f%%", 100 * e.train.value("body_explained", 0.0))
           << " | " << fmt("%.2f%%", 100 * e.train.value("garment_explained", 0.0)) << " | "
           << (e.train.value("hidden_silent", false) ? std::string("silent (ridge by CV)")
                                                     : std::to_string(e.train.value("hidden", 0)) + ", " + fmt("%g", e.train.value("decay", 0.0)))
           << " | " << m << " | " << fmt("%.2f", mj.value("shape_error_mm", 0.0)) << " | "
           << fmt("%.2f", mj.value("position_error_mm", 0.0)) << " |\n";
      }
    }
    if (entries.size() > 2) {
      md << "\n## Extended table: every garment size\n\n| garment | vertices | prediction s | removal s | position mm | shape mm | PBS s |\n|---|---|---|---|---|---|---|\n";
      for (const auto& e : entries)
        md << "| " << e.label << " | " << e.eval.vertices << " | " << fmt("%.5f", e.eval.mean(&BE::predict_cold_time)) << " | "
           << fmt("%.5f", e.eval.mean(&BE::refine_cold_time)) << " | " << fmt("%.2f", 1000 * e.eval.mean(&BE::position_error)) << " | "
           << fmt("%.2f", 1000 * e.eval.mean(&BE::shape_error)) << " | " << fmt("%.1f", e.eval.mean(&BE::pbs_time)) << " |\n";
    }
    for (const auto& e : entries) {
      nlohmann::json ej = pipeline::to_json(e.eval);
      ej["summary"] = {{"predict_time_s", e.eval.mean(&BE::predict_cold_time)}, {"refine_time_s", e.eval.mean(&BE::refine_cold_time)},
                       {"predict_warm_time_s", e.eval.mean(&BE::predict_time)}, {"refine_warm_time_s", e.eval.mean(&BE::refine_time)},
                       {"position_error_mm", 1000 * e.eval.mean(&BE::position_error)},
                       {"shape_error_mm", 1000 * e.eval.mean(&BE::shape_error)}, {"pbs_time_s", e.eval.mean(&BE::pbs_time)}};
      for (const char* c : {"S", "M", "L"})
        ej["summary"]["by_class"][c] = {{"position_error_mm", 1000 * e.eval.mean(&BE::position_error, c)},
                                        {"shape_error_mm", 1000 * e.eval.mean(&BE::shape_error, c)}};
      ej["train"] = e.train;
      if (e.full)
        ej["full_resolution"] = {{"vertices", e.full->vertices}, {"predict_time_s", e.full->predict_time},
                                 {"refine_time_s", e.full->refine_time}, {"inside_before", e.full->inside_before},
                                 {"inside_after", e.full->inside_after}, {"edges_through_before", e.full->edges_before},
                                 {"edges_through_after", e.full->edges_after}, {"self_intersections_before", e.full->self_before}, {"self_intersections_untangled", e.full->self_untangled}, {"untangle_time_s", e.full->untangle_time},
                                 {"self_intersections_after", e.full->self_after}};
      ej["drape_dataset"] = e.data.garment;
      js["rules"].push_back(ej);
    }
    js["refine"] = {{"clearance_m", a->refine.clearance}, {"w_penetration", a->refine.w_penetration},
                    {"w_smoothness", a->refine.w_smoothness}, {"w_damping", a->refine.w_damping},
                    {"iterations", a->refine.iterations}, {"edge_points", a->refine.edge_points},
                    {"face_points", a->refine.face_points}};
    js["original"] = nlohmann::json::object();
    for (const auto& e : entries)
      if (e.original)
        js["original"][e.rule.garment + "_" + e.rule.size] = {{"vertices", e.original->vertices},
                                                              {"predict_time_s", e.original->predict_time_s},
                                                              {"refine_time_s", e.original->refine_time_s},
                                                              {"position_error_mm", e.original->position_error_mm},
                                                              {"shape_error_mm", e.original->shape_error_mm}};
    std::vector<std::string> written = {(fs::path(a->output) / "table1.md").string(), (fs::path(a->output) / "table1.json").string()};
    if (!a->no_figures) {
      std::vector<Entry> main(entries.begin(), entries.begin() + static_cast<long>(nmain));
      write_figures(main, a->output, written);
    }
    std::string text = md.str();
    if (written.size() > 2) {
      text += "\nFigures: ";
      for (size_t i = 2; i < written.size(); ++i) text += (i > 2 ? ", " : "") + fs::path(written[i]).filename().string();
      text += "\n";
    }
    write_text_atomic(fs::path(a->output) / "table1.md", text);
    write_json_atomic(fs::path(a->output) / "table1.json", js);
    std::printf("%s\n", text.c_str());
    for (const auto& w : written) std::printf("wrote %s\n", w.c_str());
  });
}

}  // namespace vfit::app
