#include "vfit/pipeline/fit_sizes.hpp"

#include "vfit/core/timer.hpp"

#include "vfit/core/error.hpp"
#include "vfit/core/paths.hpp"
#include "vfit/patterns/pattern.hpp"
#include "vfit/pipeline/upsample.hpp"
#include "vfit/sim/garment.hpp"

#include <algorithm>
#include <chrono>
#include <optional>

namespace vfit::pipeline {

namespace fs = std::filesystem;

SizeRules load_size_rules(const fs::path& dir, const std::string& garment, const fs::path& pattern_in) {
  SizeRules out;
  out.garment = garment;
  out.pattern = pattern_in.empty() ? pattern_dir() / (garment + ".json") : pattern_in;
  if (!fs::exists(out.pattern)) throw InputError(out.pattern, "no pattern for garment '" + garment + "'");
  if (!fs::is_directory(dir)) throw InputError(dir, "not a rules folder");
  out.sizes = patterns::pattern_sizes(out.pattern);
  const std::string hash = file_hash(out.pattern);
  for (const std::string& size : out.sizes) {
    const fs::path file = dir / (garment + "-" + size + ".rule");
    if (!fs::exists(file))
      throw InputError(file, "missing: the rules folder has no rule for size " + size + " of the " + garment +
                                 " (train it with vfit train, or run the main job)");
    learn::Rule r = learn::read_rule(file);
    if (r.garment != garment) throw InputError(file, "a rule of the " + r.garment + ", not the " + garment);
    if (r.size != size) throw InputError(file, "a rule of size " + r.size + ", not " + size);
    if (r.garment_rest.empty())
      throw InputError(file, "the rule has no garment rest shape (trained by an older vfit); train it again");
    if (r.garment_rest.pattern_hash != hash)
      throw InputError(file, "trained on another version of " + out.pattern.string() + " (pattern hash " +
                                 r.garment_rest.pattern_hash + ", the file's is " + hash + "); train it again");
    out.rules.push_back(std::move(r));
  }
  return out;
}

SizeFitter::SizeFitter(SizeRules rules, fit::FitThresholds thresholds, FitSizesOptions options)
    : m_rules(std::move(rules)),
      m_thresholds(std::move(thresholds)),
      m_opt(options),
      m_measurer(body::BodyModel::shipped().faces(), options.fit) {
  if (m_opt.refine)
    for (const learn::Rule& rule : m_rules.rules) {
      // Two-level for a rule at the pattern's own resolution: the coarse meshing first (cheap),
      // the own one only when the rule is fine enough for it to matter.
      std::optional<Eigen::SparseMatrix<double>> space;
      if (m_opt.coarse_space_edge > 0) {
        const sim::Garment coarse = sim::make_garment(m_rules.pattern, rule.size, m_opt.coarse_space_edge);
        if (coarse_enough(coarse.welded_vertices(), rule.garment_vertices()))
          space = two_level_space(rule, coarse, sim::make_garment(m_rules.pattern, rule.size, 0));
      }
      m_refiners.emplace_back(rule.garment_faces, body::BodyModel::shipped().faces(), m_opt.refine_options, space ? &*space : nullptr);
    }
  m_hints.resize(m_rules.rules.size());
  // Each refiner's and each size's measure's first call seeds its nearest-point hints from a k-d
  // tree search (BodyProximity): done here, on the model's default body, so that every report —
  // the first one too — walks from hints of an earlier body (measured: the first report took
  // 52 ms, the others 32 ms).
  report(body::BodyModel::shipped().build(body::BodyParams{}));
}

fit::FitReport SizeFitter::report(const body::Body& body, const body::Measurements* measurements, std::vector<TriMesh>* garments,
                                  const std::string& only_size) {
  if (!only_size.empty() && std::find(m_rules.sizes.begin(), m_rules.sizes.end(), only_size) == m_rules.sizes.end())
    throw InputError("unknown size '" + only_size + "' of the " + m_rules.garment);
  fit::FitReport rep;
  rep.garment = m_rules.garment;
  m_measurer.set_body(measurements ? fit::make_fit_body(body, *measurements) : fit::make_fit_body(body));
  rep.body = m_measurer.body().measurements;
  std::vector<std::string> sizes;
  std::vector<nlohmann::json> charts;
  if (garments) garments->clear();
  for (size_t i = 0; i < m_rules.rules.size(); ++i) {
    const learn::Rule& rule = m_rules.rules[i];
    if (!only_size.empty() && rule.size != only_size) continue;
    fit::SizeFit s;
    s.size = rule.size;
    s.stretch_limit_pct = 100 * rule.garment_rest.stretch_limit;
    auto t0 = std::chrono::steady_clock::now();
    TriMesh g{rule.predict(body.skin.V), rule.garment_faces};
    const RowMatrixX3d predicted = g.V;
    s.predict_s = seconds_since(t0);
    if (m_opt.refine) {
      t0 = std::chrono::steady_clock::now();
      g.V = m_refiners[i].refine(m_measurer.body_surface(), g.V).garment;
      s.refine_s = seconds_since(t0);
    }
    t0 = std::chrono::steady_clock::now();
    s.fit = m_measurer.measure(g.V, predicted, g.F, rule.garment_rest, &m_hints[i]);
    s.measure_s = seconds_since(t0);
    sizes.push_back(rule.size);
    charts.push_back(rule.garment_rest.size_chart);
    rep.sizes.push_back(std::move(s));
    if (garments) garments->push_back(std::move(g));
  }
  rep.recommended = fit::label_sizes(rep.sizes, m_thresholds);
  rep.chart_size = fit::chart_size(sizes, charts, rep.body, &rep.chart_basis);
  return rep;
}

}  // namespace vfit::pipeline
