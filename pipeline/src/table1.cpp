#include "vfit/pipeline/table1.hpp"

#include "vfit/core/error.hpp"
#include "vfit/core/json_fields.hpp"
#include "vfit/core/paths.hpp"
#include "vfit/core/sidecar.hpp"
#include "vfit/pipeline/upsample.hpp"
#include "vfit/sim/garment.hpp"

#include <map>

namespace fs = std::filesystem;

namespace vfit::pipeline {

std::optional<OriginalFigures> original_figures(const std::string& garment, const std::string& size, const fs::path& file_in) {
  const fs::path file = file_in.empty() ? data_dir() / "table1" / "original.json" : file_in;
  const nlohmann::json doc = read_json(file);
  const JsonFields rows = JsonFields(doc, file).at("rows");
  for (std::size_t i = 0, n = rows.array_size(100); i < n; ++i) {
    const JsonFields r = rows.at(i);
    if (r.at("garment").string(64) != garment || r.at("size").string(32) != size) continue;
    OriginalFigures o;
    o.garment = garment;
    o.size = size;
    o.vertices = static_cast<int>(r.at("vertices").integer(1, 10000000));
    o.predict_time_s = r.at("predict_time_s").number(0, 1e4, "s");
    o.refine_time_s = r.at("refine_time_s").number(0, 1e4, "s");
    o.position_error_mm = r.at("position_error_mm").number(0, 1e4, "mm");
    o.shape_error_mm = r.at("shape_error_mm").number(0, 1e4, "mm");
    return o;
  }
  return std::nullopt;
}

std::string garment_label(const std::string& garment, const std::string& size) {
  if (garment == "tshirt") return "T-shirt " + size;
  if (garment == "dress") return "dress " + size;
  return garment + " " + size;
}

Table1 table1(const std::vector<std::pair<fs::path, fs::path>>& pairs, const Table1Options& opt,
              const std::function<void(const std::string&)>& progress) {
  Table1 t;
  t.options = opt;
  for (const auto& [rule_file, drapes] : pairs) {
    Table1Entry e;
    e.rule = learn::read_rule(rule_file);
    e.label = garment_label(e.rule.garment, e.rule.size);
    e.data = read_drape_dataset(drapes);
    if (fs::exists(sidecar_path(rule_file))) e.train = read_json(sidecar_path(rule_file));
    e.original = original_figures(e.rule.garment, e.rule.size);
    // The pattern as the dataset recorded it, else the shipped one of that name.
    fs::path pattern = e.data.garment.value("pattern", e.rule.garment + ".json");
    if (!fs::exists(pattern)) pattern = pattern_dir() / pattern.filename();
    const double edge = e.data.garment.value("edge_length_m", 0.0);
    // The pattern meshed at an edge length (0: its own), each meshing made once.
    std::map<double, sim::Garment> meshed;
    auto garment_at = [&](double h) -> const sim::Garment& {
      auto it = meshed.find(h);
      if (it == meshed.end()) it = meshed.emplace(h, sim::make_garment(pattern, e.rule.size, h)).first;
      return it->second;
    };
    // Two-level refinement, its coarse space the pattern's coarse meshing, for rules finer than it.
    std::optional<Eigen::SparseMatrix<double>> space;
    if (edge == 0 || edge < opt.coarse_space_edge) space = two_level_space(e.rule, garment_at(opt.coarse_space_edge), garment_at(edge));
    e.eval = evaluate_rule(e.rule, e.data, opt.evaluate, space ? &*space : nullptr);
    // A main rule learned coarser than the pattern's own mesh is also carried there and timed.
    if (static_cast<int>(t.entries.size()) < opt.main_rules && edge > 0 && opt.full_res) {
      const sim::Garment &coarse = garment_at(edge), &fine = garment_at(0);
      const auto U = welded_upsampling_matrix(coarse, fine);
      const learn::Rule fine_rule = upsample_rule(e.rule, U, fine.welded_faces);
      std::vector<RowMatrixX3d> bodies;
      for (int k : e.data.rows_of("test")) bodies.push_back(e.data.body(k));
      const auto P = edge >= opt.coarse_space_edge ? U : welded_upsampling_matrix(garment_at(opt.coarse_space_edge), fine);
      EvaluateOptions fo = opt.evaluate;
      fo.repeats = opt.full_res_repeats;
      e.full = time_rule(fine_rule, bodies, fo, &P);
    }
    t.entries.push_back(std::move(e));
    if (progress) progress(t.entries.back().label);
  }
  return t;
}

}  // namespace vfit::pipeline
