#include "vfit/body/body_dataset.hpp"

#include "vfit/core/error.hpp"
#include "vfit/core/json_fields.hpp"
#include "vfit/core/mesh_io.hpp"
#include "vfit/core/sidecar.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <limits>
#include <random>
#include <set>

namespace vfit::body {
namespace fs = std::filesystem;

namespace {

BodyParams draw(std::mt19937_64& rng, const SliderRanges& r) {
  auto u = [&](const double (&range)[2]) { return std::uniform_real_distribution<double>(range[0], range[1])(rng); };
  BodyParams p;
  p.height = u(r.height);
  p.weight = u(r.weight);
  p.muscle = u(r.muscle);
  p.breast_size = u(r.breast_size);
  p.breast_firmness = u(r.breast_firmness);
  p.proportions = u(r.proportions);
  p.age = u(r.age);
  std::uniform_real_distribution<double> g(-r.girth_sliders, r.girth_sliders);
  for (const char* name : {"bust-circ", "waist-circ", "hips-circ"}) p.measure_slider(name) = g(rng);
  return p;
}

nlohmann::json joints_json(const std::map<std::string, Eigen::Vector3d>& joints) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, c] : joints) j[name] = {c.x(), c.y(), c.z()};
  return j;
}

}  // namespace

BodyDataset generate_body_dataset(const BodyDatasetOptions& opt, const BodyModel& model,
                                  const std::function<void(int, int)>& progress) {
  if (opt.per_class < 1 || opt.test_per_class < 0 || opt.test_per_class > opt.per_class)
    throw InputError("body dataset: need per_class ≥ 1 and 0 ≤ test_per_class ≤ per_class");
  std::mt19937_64 rng(opt.seed);
  std::array<std::vector<BodyRecord>, 3> classes;
  const int total = 3 * opt.per_class;
  int accepted = 0, drawn = 0;
  constexpr int kBatch = 32;
  while (accepted < total) {
    if (drawn >= opt.max_candidates)
      throw Error("body dataset: could not fill every size class within " + std::to_string(opt.max_candidates) +
                  " candidates (S/M/L have " + std::to_string(classes[0].size()) + "/" +
                  std::to_string(classes[1].size()) + "/" + std::to_string(classes[2].size()) + ")");
    std::vector<BodyParams> batch(kBatch);
    for (auto& p : batch) p = draw(rng, opt.ranges);
    std::vector<Body> bodies(kBatch);
    std::vector<Measurements> meas(kBatch);
    tbb::parallel_for(0, kBatch, [&](int i) {
      bodies[i] = model.build(batch[i]);
      meas[i] = measure(bodies[i], model);
    });
    for (int i = 0; i < kBatch && accepted < total; ++i, ++drawn) {
      const auto cls = classify(meas[i]);
      const double h = meas[i].height;
      if (!cls || h < opt.ranges.height_band[0] || h > opt.ranges.height_band[1]) continue;
      const auto& row = kSizeChart[static_cast<int>(*cls)];
      if (meas[i].hips < row.hips_lo - opt.ranges.hips_margin || meas[i].hips > row.hips_hi + opt.ranges.hips_margin)
        continue;
      auto& bucket = classes[static_cast<int>(*cls)];
      if (static_cast<int>(bucket.size()) >= opt.per_class) continue;
      BodyRecord rec;
      rec.params = batch[i];
      rec.measurements = meas[i];
      rec.size = *cls;
      rec.joints = bodies[i].joints;
      bucket.push_back(std::move(rec));
      ++accepted;
      if (progress) progress(accepted, total);
    }
  }
  BodyDataset ds;
  ds.options = opt;
  ds.candidates_drawn = drawn;
  int index = 0;
  for (auto& bucket : classes) {
    std::vector<int> order(bucket.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<bool> test(bucket.size(), false);
    for (int k = 0; k < opt.test_per_class; ++k) test[order[k]] = true;
    for (size_t i = 0; i < bucket.size(); ++i) {
      char id[32];
      std::snprintf(id, sizeof id, "body_%03d", index++);
      bucket[i].id = id;
      bucket[i].split = test[i] ? "test" : "train";
      ds.bodies.push_back(std::move(bucket[i]));
    }
  }
  return ds;
}

nlohmann::json to_json(const BodyRecord& r) {
  return {{"id", r.id},
          {"mesh", r.id + ".obj"},
          {"size", to_string(r.size)},
          {"split", r.split},
          {"sliders", to_json(r.params)},
          {"measurements_cm", to_json_cm(r.measurements)},
          {"joints_m", joints_json(r.joints)}};
}

BodyRecord body_record_from_json(const JsonFields& j) {
  BodyRecord r;
  r.id = j.at("id").string(64);
  // The id names the body's files in the dataset folder: no path separators, no leading dot.
  if (r.id.front() == '.' ||
      r.id.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-.") != std::string::npos)
    j.at("id").fail("allowed letters, digits, '_', '-' and '.' (not first)");
  r.size = size_class_from_string(j.at("size").one_of({"S", "M", "L"}));
  r.split = j.at("split").one_of({"train", "test"});
  r.params = body_params_from_json(j.at("sliders"));
  const JsonFields m = j.at("measurements_cm");
  auto cm = [&](const char* k, double lo, double hi) { return m.at(k).number(lo, hi, "cm") / 100.0; };
  r.measurements.height = cm("height", 50, 250);
  r.measurements.bust = cm("bust", 30, 250);
  r.measurements.underbust = cm("underbust", 30, 250);
  r.measurements.waist = cm("waist", 30, 250);
  r.measurements.hips = cm("hips", 30, 250);
  r.measurements.shoulder_width = cm("shoulder_width", 10, 100);
  r.measurements.arm_length = cm("arm_length", 10, 150);
  r.measurements.inseam = cm("inseam", 10, 150);
  r.joints = joints_from_json(j.at("joints_m"));
  return r;
}

BodyRecord body_record_from_json(const nlohmann::json& j) { return body_record_from_json(JsonFields(j, {}, "body")); }

void write_body_dataset(const BodyDataset& ds, const fs::path& dir, const BodyModel& model,
                        const std::function<void(int, int)>& progress) {
  const int n = static_cast<int>(ds.bodies.size());
  for (int i = 0; i < n; ++i) {
    const BodyRecord& r = ds.bodies[i];
    const fs::path mesh = dir / (r.id + ".obj");
    write_mesh(mesh, model.build(r.params).skin);
    nlohmann::json side = to_json(r);
    side["seed"] = ds.options.seed;
    side["units"] = "metres, +Y up, +Z forward, feet on y = 0";
    write_sidecar(mesh, side);
    if (progress) progress(i + 1, n);
  }
  nlohmann::json manifest;
  manifest["format"] = "vfit-body-dataset";
  manifest["version"] = 1;
  manifest["seed"] = ds.options.seed;
  manifest["per_class"] = ds.options.per_class;
  manifest["test_per_class"] = ds.options.test_per_class;
  manifest["candidates_drawn"] = ds.candidates_drawn;
  manifest["size_chart"] = "JIS L 4005:2001 range sizes, classified by bust: S [72,79.5) M [79.5,86.5) L [86.5,94] cm";
  manifest["units"] = "meshes in metres; measurements in cm; joints in metres";
  manifest["bodies"] = nlohmann::json::array();
  for (const auto& r : ds.bodies) manifest["bodies"].push_back(to_json(r));
  write_sidecar(dir / "manifest.json", {{"seed", ds.options.seed}, {"per_class", ds.options.per_class}});
  write_json_atomic(dir / "manifest.json", manifest);
}

BodyDataset read_body_manifest(const fs::path& dir) {
  const fs::path file = dir / "manifest.json";
  if (!fs::exists(file)) throw InputError(file, "no body manifest (make one with 'vfit bodies -o " + dir.string() + "')");
  const nlohmann::json doc = read_json(file);
  const JsonFields j(doc, file);
  BodyDataset ds;
  if (!doc.is_object() || !j.has("format") || !doc["format"].is_string() || doc["format"] != "vfit-body-dataset")
    throw InputError(file, "not a vfit body manifest (expected \"format\": \"vfit-body-dataset\")");
  ds.options.seed = static_cast<std::uint64_t>(j.at("seed").integer(0, std::numeric_limits<std::int64_t>::max()));
  ds.options.per_class = static_cast<int>(j.at("per_class").integer(1, kMaxBodiesPerClass));
  ds.options.test_per_class = static_cast<int>(j.at("test_per_class").integer(0, ds.options.per_class));
  ds.candidates_drawn = static_cast<int>(j.integer("candidates_drawn", 0, std::numeric_limits<int>::max(), 0));
  const JsonFields bodies = j.at("bodies");
  const std::size_t n = bodies.array_size(3 * kMaxBodiesPerClass);
  std::set<std::string> ids;
  for (std::size_t i = 0; i < n; ++i) {
    ds.bodies.push_back(body_record_from_json(bodies.at(i)));
    if (!ids.insert(ds.bodies.back().id).second) bodies.at(i).at("id").fail("the id is listed twice");
  }
  return ds;
}

Body load_dataset_body(const fs::path& dir, const BodyRecord& record, const BodyModel& model) {
  Body b;
  b.skin = read_body_mesh(dir / (record.id + ".obj"), model);
  b.joints = record.joints;
  return b;
}

}  // namespace vfit::body
