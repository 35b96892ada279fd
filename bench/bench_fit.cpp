// The fit report checked against the simulator (issue 14, items 3 and 4): on every body of the
// drape datasets' chosen split, the fit measures of the learned garment (rule → prediction →
// refinement) against the same measures on the PBS drape of every size; per-region ease error
// (mm) and stretch error (percentage points), the agreement of the recommended size (learned vs
// PBS-based), how often the size chart alone agrees with the PBS-based size, and the time of a
// cold fit report of all sizes (a new body each call; body fit excluded; one thread): the first
// pass, and each body's best of --passes cold calls (every call's previous body another one), so
// that a stall of this shared machine is not taken for the code's time.
//
//   build/bench/bench_fit --rules out/table1/rules --drapes out/table1/drapes --garment tshirt [--split test|all] [--passes 3] [--json F]
//       [--second-drapes DIR]  (PBS drapes made another way, e.g. vfit dataset --reference-body: how well defined the PBS-based size is)
// The drapes folder holds <garment>-<size>/ datasets of the same bodies (vfit dataset).
#include "vfit/core/atomic_file.hpp"
#include "vfit/core/blas_threads.hpp"
#include "vfit/core/error.hpp"
#include "vfit/pipeline/drape_dataset.hpp"
#include "vfit/pipeline/fit_sizes.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>

using namespace vfit;

int main(int argc, char** argv) {
  set_blas_threads(1);
  CLI::App app{"Learned fit report vs the PBS drapes' fit, per region and size; recommended-size agreement; timing."};
  std::string rules_dir, drapes_dir, garment, split = "test", json_out;
  app.add_option("--rules", rules_dir, "rules folder")->required();
  app.add_option("--drapes", drapes_dir, "folder of <garment>-<size> drape datasets")->required();
  app.add_option("--garment", garment, "garment")->required();
  app.add_option("--split", split, "bodies to check: test, train or all")->check(CLI::IsMember({"test", "train", "all"}));
  app.add_option("--json", json_out, "write the figures here too");
  bool no_refine = false;
  app.add_flag("--no-refine", no_refine, "measure the learned garments before the interpenetration removal");
  std::string second_dir;
  app.add_option("--second-drapes", second_dir,
                 "another folder of PBS drape datasets of the same bodies and sizes (e.g. vfit dataset --reference-body): its "
                 "recommended sizes against the first folder's and against the learned ones (how well defined the PBS-based size is)");
  int passes = 3;
  app.add_option("--passes", passes,
                 "timing passes over the bodies: each body's best of this many cold reports (each call's previous body another) "
                 "is printed beside the first pass, so that a stall of the machine does not stand for the code")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  try {
    const auto rules = pipeline::load_size_rules(rules_dir, garment);
    const auto thresholds = fit::load_thresholds();
    std::vector<pipeline::DrapeDataset> data;
    for (const auto& s : rules.sizes) data.push_back(pipeline::read_drape_dataset(std::filesystem::path(drapes_dir) / (garment + "-" + s)));
    std::vector<pipeline::DrapeDataset> data2;
    if (!second_dir.empty())
      for (const auto& s : rules.sizes) data2.push_back(pipeline::read_drape_dataset(std::filesystem::path(second_dir) / (garment + "-" + s)));
    int second_n = 0, second_agree = 0, second_learned = 0;
    const std::filesystem::path bodies = data[0].garment.at("bodies").get<std::string>();
    // A body's row in a dataset (−1: not there).
    auto row_of = [](const pipeline::DrapeDataset& d, const std::string& id) {
      for (size_t k = 0; k < d.rows.size(); ++k)
        if (d.rows[k].id == id) return static_cast<int>(k);
      return -1;
    };
    // Bodies usable in every size's dataset, of the split.
    std::vector<std::string> ids;
    std::vector<std::vector<int>> row;  // per body, its row in each size's dataset
    for (size_t i = 0; i < data[0].rows.size(); ++i) {
      const auto& r0 = data[0].rows[i];
      if (split != "all" && r0.split != split) continue;
      std::vector<int> rr = {static_cast<int>(i)};
      for (size_t s = 1; s < data.size(); ++s) {
        const int found = row_of(data[s], r0.id);
        if (found < 0) break;
        rr.push_back(found);
      }
      if (rr.size() != data.size()) continue;
      ids.push_back(r0.id);
      row.push_back(rr);
    }
    if (ids.empty()) throw InputError(drapes_dir, "no body of split '" + split + "' is draped in every size");

    const int nr = fit::kFitRegions;
    std::vector<std::vector<double>> ease_err(nr), stretch_err(nr), mean_err(nr), weft_err(nr);
    int agree = 0, chart_agree = 0, learned_chart = 0;
    std::vector<double> t_report, t_known;
    std::vector<body::Body> kept_bodies;
    std::vector<body::Measurements> kept_known;
    std::vector<std::array<double, 4>> time_split;  // per report: predict, refine, measure, the rest (regions, labels, JSON), s
    pipeline::FitSizesOptions fo;
    fo.refine = !no_refine;
    pipeline::SizeFitter fitter(rules, thresholds, fo);
    std::map<std::string, int> pbs_sizes, learned_sizes;
    nlohmann::json per_body = nlohmann::json::array();
    std::printf("%-10s %-6s %-8s %-8s %-6s %-7s %s\n", "body", "class", "PBS", "learned", "chart", "ms", "refine ms per size");
    for (size_t b = 0; b < ids.size(); ++b) {
      const body::Body body = body::read_body(bodies / (ids[b] + ".obj"));
      // Timed as a shopper's request: the body's measurements known (from its body fit), a new body.
      const body::Measurements known = body::measure(body);
      kept_bodies.push_back(body);
      kept_known.push_back(known);
      const auto t0 = std::chrono::steady_clock::now();
      const fit::FitReport learned = fitter.report(body, &known);
      const std::string json_text = fit::to_json(learned).dump();
      t_known.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      {
        double tp = 0, tr = 0, tm = 0;
        for (const auto& sf : learned.sizes) {
          tp += sf.predict_s;
          tr += sf.refine_s;
          tm += sf.measure_s;
        }
        time_split.push_back({tp, tr, tm, t_known.back() - tp - tr - tm});
      }
      // The PBS drapes measured the same way.
      fit::FitMeasurer m(fit::make_fit_body(body));
      std::vector<fit::SizeFit> pbs(rules.sizes.size());
      for (size_t s = 0; s < rules.sizes.size(); ++s) {
        pbs[s].size = rules.sizes[s];
        pbs[s].stretch_limit_pct = 100 * rules.rules[s].garment_rest.stretch_limit;
        pbs[s].fit = m.measure(data[s].drape(row[b][s]), rules.rules[s].garment_faces, rules.rules[s].garment_rest);
      }
      const fit::Recommendation pbs_rec = fit::label_sizes(pbs, thresholds);
      // The second folder's PBS drapes of this body, where it has them in every size.
      std::string second_size;
      if (!data2.empty()) {
        std::vector<fit::SizeFit> pbs2(rules.sizes.size());
        bool all = true;
        for (size_t s = 0; s < rules.sizes.size() && all; ++s) {
          const int found = row_of(data2[s], ids[b]);
          all = found >= 0;
          if (!all) break;
          pbs2[s].size = rules.sizes[s];
          pbs2[s].stretch_limit_pct = pbs[s].stretch_limit_pct;
          pbs2[s].fit = m.measure(data2[s].drape(found), rules.rules[s].garment_faces, rules.rules[s].garment_rest);
        }
        if (all) {
          second_size = fit::label_sizes(pbs2, thresholds).size;
          ++second_n;
          second_agree += second_size == pbs_rec.size;
          second_learned += second_size == learned.recommended.size;
        }
      }
      for (size_t s = 0; s < rules.sizes.size(); ++s)
        for (int r = 0; r < nr; ++r) {
          const auto& a = learned.sizes[s].fit.regions[r];
          const auto& p = pbs[s].fit.regions[r];
          if (!a || !p) continue;
          ease_err[r].push_back(std::abs(a->ease_mean_mm - p->ease_mean_mm));
          stretch_err[r].push_back(std::abs(a->stretch_p95_pct - p->stretch_p95_pct));
          mean_err[r].push_back(std::abs(a->stretch_mean_pct - p->stretch_mean_pct));
          weft_err[r].push_back(std::abs(a->weft_mean_pct - p->weft_mean_pct));
        }
      agree += learned.recommended.size == pbs_rec.size;
      chart_agree += learned.chart_size == pbs_rec.size;
      learned_chart += learned.chart_size == learned.recommended.size;
      ++pbs_sizes[pbs_rec.size];
      ++learned_sizes[learned.recommended.size];
      std::string refine_ms;
      for (const auto& sf : learned.sizes) refine_ms += (refine_ms.empty() ? "" : " ") + std::to_string(static_cast<int>(std::lround(1000 * sf.refine_s)));
      std::printf("%-10s %-6s %-8s %-8s %-6s %-7.1f %-18s PBS: %s%s\n", ids[b].c_str(), data[0].rows[row[b][0]].size_class.c_str(), pbs_rec.size.c_str(),
                  learned.recommended.size.c_str(), learned.chart_size.c_str(), 1000 * t_known.back(), refine_ms.c_str(),
                  pbs_rec.reason.c_str(), second_size.empty() ? "" : ("; second drapes' PBS: " + second_size).c_str());
      if (learned.recommended.size != pbs_rec.size) {
        std::printf("%38s learned: %s\n", "", learned.recommended.reason.c_str());
        // Where they part: each region of each size, learned vs PBS (girth stretch, contact
        // pressure and share in contact, mean ease), for the regions labelled differently.
        for (size_t s = 0; s < rules.sizes.size(); ++s)
          for (int r = 0; r < nr; ++r) {
            const auto& la = learned.sizes[s].labels.regions[r];
            const auto& lp = pbs[s].labels.regions[r];
            const auto& a = learned.sizes[s].fit.regions[r];
            const auto& p = pbs[s].fit.regions[r];
            if (!la || !lp || !a || !p || la->label == lp->label) continue;
            std::printf("%38s %s %-10s learned %-9s girth %4.1f %% pressure %4.2f kPa (contact %3.0f %%) ease %5.1f mm | "
                        "PBS %-9s girth %4.1f %% pressure %4.2f kPa (contact %3.0f %%) ease %5.1f mm\n",
                        "", rules.sizes[s].c_str(), fit::to_string(static_cast<fit::FitRegion>(r)), fit::to_string(la->label),
                        a->weft_mean_pct, a->pressure_mean_kpa, 100 * a->contact_fraction, a->ease_mean_mm, fit::to_string(lp->label),
                        p->weft_mean_pct, p->pressure_mean_kpa, 100 * p->contact_fraction, p->ease_mean_mm);
          }
      }
      // Every region's measures, learned and PBS, per size (for studying the labels offline).
      nlohmann::json sizes_json = nlohmann::json::object();
      for (size_t s = 0; s < rules.sizes.size(); ++s) {
        nlohmann::json regions = nlohmann::json::object();
        for (int r = 0; r < nr; ++r) {
          const auto& a = learned.sizes[s].fit.regions[r];
          const auto& p = pbs[s].fit.regions[r];
          if (!a || !p) continue;
          auto measures = [](const fit::RegionFit& f) {
            return nlohmann::json{{"ease_mean_mm", f.ease_mean_mm}, {"ease_min_mm", f.ease_min_mm}, {"girth_stretch_pct", f.weft_mean_pct},
                                  {"stretch_mean_pct", f.stretch_mean_pct}, {"stretch_p95_pct", f.stretch_p95_pct},
                                  {"pressure_mean_kpa", f.pressure_mean_kpa}, {"contact_fraction", f.contact_fraction}};
          };
          regions[fit::to_string(static_cast<fit::FitRegion>(r))] = {{"learned", measures(*a)}, {"pbs", measures(*p)}};
        }
        sizes_json[rules.sizes[s]] = regions;
      }
      per_body.push_back({{"id", ids[b]}, {"pbs_size", pbs_rec.size}, {"learned_size", learned.recommended.size},
                          {"chart_size", learned.chart_size}, {"report_s", t_known.back()}, {"json_bytes", json_text.size()},
                          {"regions", sizes_json}});
      if (!second_size.empty()) per_body.back()["second_pbs_size"] = second_size;
    }
    // The same including the body's measurement (a body given as a mesh), bodies in turn.
    for (size_t b = 0; b < ids.size(); ++b) {
      const body::Body body = body::read_body(bodies / (ids[b] + ".obj"));
      const auto t0 = std::chrono::steady_clock::now();
      const std::string json_text = fit::to_json(fitter.report(body)).dump();
      t_report.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    // More timing passes (known measurements): each body's best cold report.
    std::vector<double> t_best = t_known;
    for (int pass = 1; pass < passes; ++pass)
      for (size_t b = 0; b < ids.size(); ++b) {
        const auto t0 = std::chrono::steady_clock::now();
        const std::string json_text = fit::to_json(fitter.report(kept_bodies[b], &kept_known[b])).dump();
        t_best[b] = std::min(t_best[b], std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
    auto mean = [](const std::vector<double>& v) {
      double s = 0;
      for (double x : v) s += x;
      return v.empty() ? 0.0 : s / v.size();
    };
    auto maxv = [](const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); };
    nlohmann::json out;
    out["garment"] = garment;
    out["split"] = split;
    out["bodies"] = ids.size();
    std::printf("\n%s, %zu bodies (%s), %zu sizes: learned fit vs PBS fit\n", garment.c_str(), ids.size(), split.c_str(), rules.sizes.size());
    std::printf("%-12s %6s %18s %20s %24s %24s\n", "region", "n", "ease error mm", "girth error pts", "mean-stretch error pts", "p95-stretch error pts");
    std::printf("%-12s %6s %9s %8s %10s %9s %12s %11s %12s %11s\n", "", "", "mean", "max", "mean", "max", "mean", "max", "mean", "max");
    double ease_all = 0, stretch_all = 0, mean_all = 0, weft_all = 0;
    int n_all = 0;
    for (int r = 0; r < nr; ++r) {
      if (ease_err[r].empty()) continue;
      const char* name = fit::to_string(static_cast<fit::FitRegion>(r));
      std::printf("%-12s %6zu %9.2f %8.2f %10.2f %9.2f %12.2f %11.2f %12.2f %11.2f\n", name, ease_err[r].size(), mean(ease_err[r]), maxv(ease_err[r]),
                  mean(weft_err[r]), maxv(weft_err[r]), mean(mean_err[r]), maxv(mean_err[r]), mean(stretch_err[r]), maxv(stretch_err[r]));
      out["regions"][name] = {{"n", ease_err[r].size()}, {"ease_error_mm_mean", mean(ease_err[r])}, {"ease_error_mm_max", maxv(ease_err[r])},
                              {"girth_stretch_error_points_mean", mean(weft_err[r])}, {"girth_stretch_error_points_max", maxv(weft_err[r])},
                              {"mean_stretch_error_points_mean", mean(mean_err[r])}, {"mean_stretch_error_points_max", maxv(mean_err[r])},
                              {"p95_stretch_error_points_mean", mean(stretch_err[r])}, {"p95_stretch_error_points_max", maxv(stretch_err[r])}};
      for (size_t k = 0; k < ease_err[r].size(); ++k) {
        ease_all += ease_err[r][k];
        stretch_all += stretch_err[r][k];
        mean_all += mean_err[r][k];
        weft_all += weft_err[r][k];
        ++n_all;
      }
    }
    const double n = static_cast<double>(ids.size());
    std::vector<double> ms = t_report, mk = t_known, mb = t_best;
    std::sort(ms.begin(), ms.end());
    std::sort(mk.begin(), mk.end());
    std::sort(mb.begin(), mb.end());
    std::printf("all regions: ease error %.2f mm, girth-stretch error %.2f points, mean-stretch error %.2f points, "
                "p95-stretch error %.2f points (means over region × size × body)\n",
                ease_all / n_all, weft_all / n_all, mean_all / n_all, stretch_all / n_all);
    out["girth_stretch_error_points_mean"] = weft_all / n_all;
    out["mean_stretch_error_points_mean"] = mean_all / n_all;
    std::printf("recommended size, learned = PBS-based: %d of %zu (%.0f %%); size chart = PBS-based: %d (%.0f %%); chart = learned: %d\n",
                agree, ids.size(), 100 * agree / n, chart_agree, 100 * chart_agree / n, learned_chart);
    if (!data2.empty()) {
      std::printf("second drapes (%s), %d bodies draped there in every size: their PBS-based size = the first's on %d (%.0f %%), "
                  "= the learned on %d (%.0f %%)\n",
                  second_dir.c_str(), second_n, second_agree, second_n ? 100.0 * second_agree / second_n : 0.0, second_learned,
                  second_n ? 100.0 * second_learned / second_n : 0.0);
      out["second_drapes"] = {{"folder", second_dir}, {"bodies", second_n}, {"pbs_agreement", second_agree}, {"learned_agreement", second_learned}};
    }
    std::printf("cold fit report of %zu sizes (regions + predict + refine + measure + JSON, a new body each call, 1 thread): "
                "median %.1f ms, max %.1f ms; with the body's measurement too: median %.1f ms, max %.1f ms\n",
                rules.sizes.size(), 1000 * mk[mk.size() / 2], 1000 * mk.back(), 1000 * ms[ms.size() / 2], 1000 * ms.back());
    {
      std::array<std::vector<double>, 4> parts;
      for (const auto& sp : time_split)
        for (int k = 0; k < 4; ++k) parts[k].push_back(1000 * sp[k]);
      const char* names[4] = {"prediction", "refinement", "measures", "body regions, labels and JSON"};
      std::printf("  of which (median / max over the reports, ms):");
      for (int k = 0; k < 4; ++k) {
        std::vector<double> v = parts[k];
        std::sort(v.begin(), v.end());
        std::printf("%s %s %.1f / %.1f", k ? "," : "", names[k], v[v.size() / 2], v.back());
        out["report_split_ms_median"][names[k]] = v[v.size() / 2];
      }
      std::printf("; the first report %.1f ms\n", 1000 * t_known.front());
    }
    if (passes > 1)
      std::printf("each body's best of %d cold reports (measurements known): median %.1f ms, max %.1f ms\n", passes, 1000 * mb[mb.size() / 2],
                  1000 * mb.back());
    out["timing_passes"] = passes;
    out["report_known_measurements_best_ms_median"] = 1000 * mb[mb.size() / 2];
    out["report_known_measurements_best_ms_max"] = 1000 * mb.back();
    out["report_known_measurements_ms_median"] = 1000 * mk[mk.size() / 2];
    out["report_known_measurements_ms_max"] = 1000 * mk.back();
    out["ease_error_mm_mean"] = ease_all / n_all;
    out["p95_stretch_error_points_mean"] = stretch_all / n_all;
    out["size_agreement"] = agree / n;
    out["chart_agreement_with_pbs"] = chart_agree / n;
    out["report_ms_median"] = 1000 * ms[ms.size() / 2];
    out["report_ms_max"] = 1000 * ms.back();
    out["pbs_sizes"] = pbs_sizes;
    out["learned_sizes"] = learned_sizes;
    out["per_body"] = per_body;
    if (!json_out.empty()) write_text_atomic(json_out, out.dump(1) + "\n");
  } catch (const Error& e) {
    std::fprintf(stderr, "bench_fit: %s\n", e.what());
    return 1;
  }
  return 0;
}
