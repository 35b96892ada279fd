// `vfit serve`: the fitting page and its JSON / binary API over HTTP (cpp-httplib), from the rules.
#include "commands.hpp"

#include "vfit/body/measurement_regression.hpp"
#include "vfit/core/error.hpp"
#include "vfit/core/paths.hpp"
#include "vfit/core/timer.hpp"
#include "vfit/pipeline/fit_sizes.hpp"

#include <httplib.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

namespace vfit::app {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return 1000 * seconds_since(t0); }

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

/// A binary reply: u32 length of a JSON header, the header (padded to 4 bytes), then the
/// arrays it lists as {"name", "type": "f32"|"u32", "offset" (bytes from the start), "count"}.
class Packet {
public:
  void add(const std::string& name, const Eigen::MatrixXf& a) { add_raw(name, "f32", a.data(), a.size()); }
  void add(const std::string& name, const Eigen::Matrix<std::uint32_t, Eigen::Dynamic, Eigen::Dynamic>& a) {
    add_raw(name, "u32", a.data(), a.size());
  }
  std::string finish(nlohmann::json header) {
    // The header's length depends on the offsets it lists: lay it out with room for their digits.
    auto list = [&](size_t head) {
      header["buffers"] = nlohmann::json::array();
      size_t off = head;
      for (const auto& b : m_buffers) {
        header["buffers"].push_back({{"name", b.name}, {"type", b.type}, {"offset", off}, {"count", b.bytes.size() / 4}});
        off += b.bytes.size();
      }
      return header.dump();
    };
    const size_t head = (4 + list(0).size() + 12 * m_buffers.size() + 3) / 4 * 4;
    const std::string text = list(head);
    if (4 + text.size() > head) throw Error("serve: packet header overflow");
    std::string out(head, ' ');
    const std::uint32_t n = static_cast<std::uint32_t>(head - 4);
    std::memcpy(out.data(), &n, 4);
    std::memcpy(out.data() + 4, text.data(), text.size());
    for (const auto& b : m_buffers) out += b.bytes;
    return out;
  }

private:
  struct Buffer {
    std::string name, type, bytes;
  };
  std::vector<Buffer> m_buffers;
  void add_raw(const std::string& name, const char* type, const void* data, Eigen::Index count) {
    m_buffers.push_back({name, type, std::string(static_cast<const char*>(data), static_cast<const char*>(data) + 4 * count)});
  }
};

struct Garment {
  std::vector<std::string> sizes;
  std::unique_ptr<pipeline::SizeFitter> fitter;  // every size, or one (SizeFitter::report's only_size)
  std::mutex mutex;                               // the fitter holds per-body state
};

Eigen::MatrixXf positions_f32(const RowMatrixX3d& V) {
  Eigen::MatrixXf out(3, V.rows());  // column-major 3×N = x0 y0 z0 x1 …
  for (Eigen::Index i = 0; i < V.rows(); ++i) out.col(i) = V.row(i).transpose().cast<float>();
  return out;
}
Eigen::Matrix<std::uint32_t, Eigen::Dynamic, Eigen::Dynamic> faces_u32(const RowMatrixX3i& F) {
  Eigen::Matrix<std::uint32_t, Eigen::Dynamic, Eigen::Dynamic> out(3, F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) out.col(f) = F.row(f).transpose().cast<std::uint32_t>();
  return out;
}

void reply_error(httplib::Response& res, int status, const std::string& msg) {
  res.status = status;
  res.set_content(nlohmann::json{{"error", msg}}.dump(), "application/json");
}

}  // namespace

void add_serve_command(CLI::App& app) {
  struct Args {
    std::string rules, host = "127.0.0.1", web;
    int port = 8080, samples = 200;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("serve", "Serve the fitting page and its API (measurements in, every size's drape and fit out).");
  cmd->footer(
      "Example: vfit serve --rules out/table1/rules   then open http://127.0.0.1:8080/\n"
      "API: GET /api/garments; GET /api/topology?garment=G (binary: faces); POST /api/fit with JSON\n"
      "{\"garment\": \"tshirt\", \"height\": 160, \"bust\": 84, \"waist\": 66, \"hips\": 92 (cm), \"sizes\": [\"M\"] (optional),\n"
      " \"map\": \"stretch\"|\"pressure\"|\"ease\"} → binary: a JSON header (the fit report, times) and float32 arrays.\n"
      "Bad requests get 4xx with {\"error\": …}; bodies over 64 kB are refused (413). SIGTERM or SIGINT stops it cleanly.");
  cmd->add_option("--rules", a->rules, "rules folder with every size of tshirt and/or dress")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--port", a->port, "TCP port")->capture_default_str()->check(in_range(1, 65535));
  cmd->add_option("--host", a->host, "address to bind (localhost by default; 0.0.0.0 for every interface)")->capture_default_str();
  cmd->add_option("--web", a->web, "the page's folder (default: the source tree's web/)")->check(CLI::ExistingDirectory);
  cmd->add_option("--body-samples", a->samples, "sample bodies of the measurement regression")->capture_default_str()->check(in_range(30, 5000));
  cmd->callback([a] {
    const fs::path web = a->web.empty() ? data_dir().parent_path() / "web" : fs::path(a->web);
    if (!fs::exists(web / "index.html")) throw InputError(web, "no index.html (give --web)");
    std::map<std::string, std::unique_ptr<Garment>> garments;
    const auto thresholds = fit::load_thresholds();
    for (const char* name : {"tshirt", "dress"}) {
      if (!fs::exists(fs::path(a->rules) / (std::string(name) + "-M.rule"))) continue;
      auto g = std::make_unique<Garment>();
      auto rules = pipeline::load_size_rules(a->rules, name);
      g->sizes = rules.sizes;
      g->fitter = std::make_unique<pipeline::SizeFitter>(std::move(rules), thresholds);
      garments[name] = std::move(g);
    }
    if (garments.empty()) throw InputError(a->rules, "no rules of the tshirt or the dress (tshirt-M.rule, dress-M.rule, …)");
    std::printf("fitting bodies to measurements: %d sample bodies … ", a->samples);
    std::fflush(stdout);
    const auto t0 = Clock::now();
    const body::MeasurementRegression regression(body::BodyModel::shipped(), a->samples);
    std::printf("%.1f s; the bodies meet the requested measurements within %.1f cm, girth levels within %.1f cm (p95)\n",
                ms_since(t0) / 1000, 100 * regression.error_p95(), 100 * regression.level_error_p95());

    httplib::Server svr;
    svr.set_payload_max_length(64 * 1024);
    svr.set_mount_point("/", web.string());
    svr.set_mount_point("/three", (web / "node_modules" / "three").string());
    svr.Get("/api/garments", [&](const httplib::Request&, httplib::Response& res) {
      nlohmann::json j;
      for (const auto& [name, g] : garments) j["garments"][name] = {{"sizes", g->sizes}};
      j["body_regression_error_p95_cm"] = 100 * regression.error_p95();
      j["body_level_error_p95_cm"] = 100 * regression.level_error_p95();
      j["version"] = version_string();
      res.set_content(j.dump(), "application/json");
    });
    svr.Get("/api/topology", [&](const httplib::Request& req, httplib::Response& res) {
      const std::string name = req.get_param_value("garment");
      auto it = garments.find(name);
      if (it == garments.end()) return reply_error(res, 404, "unknown garment '" + name + "'");
      Packet p;
      p.add("body.faces", faces_u32(body::BodyModel::shipped().faces()));
      for (const auto& r : it->second->fitter->rules().rules) p.add(r.size + ".faces", faces_u32(r.garment_faces));
      res.set_content(p.finish({{"garment", name}, {"sizes", it->second->sizes}}), "application/octet-stream");
    });
    svr.Post("/api/fit", [&](const httplib::Request& req, httplib::Response& res) {
      const auto t_start = Clock::now();
      nlohmann::json in;
      try {
        in = nlohmann::json::parse(req.body);
      } catch (const nlohmann::json::exception&) {
        return reply_error(res, 400, "the request body is not JSON");
      }
      try {
        if (!in.is_object()) return reply_error(res, 400, "the request must be a JSON object");
        const std::string name = in.value("garment", "");
        auto it = garments.find(name);
        if (it == garments.end()) return reply_error(res, 404, "unknown garment '" + name + "'");
        auto cm = [&](const char* key) {
          if (!in.contains(key) || !in[key].is_number()) throw InputError(std::string(key) + ": a number in cm is required");
          return in[key].get<double>() / 100;
        };
        const double height = cm("height"), bust = cm("bust"), waist = cm("waist"), hips = cm("hips");
        const std::string map = in.value("map", "stretch");
        if (map != "stretch" && map != "pressure" && map != "ease") return reply_error(res, 400, "map: stretch, pressure or ease");
        Garment& g = *it->second;
        std::string only;
        if (in.contains("sizes")) {
          if (!in["sizes"].is_array() || in["sizes"].size() != 1 || !in["sizes"][0].is_string())
            return reply_error(res, 400, "sizes: a list of one size, or leave it out for every size");
          only = in["sizes"][0].get<std::string>();
          if (std::find(g.sizes.begin(), g.sizes.end(), only) == g.sizes.end())
            return reply_error(res, 400, "unknown size '" + only + "'");
        }
        auto t0 = Clock::now();
        const body::Body body = body::BodyModel::shipped().build(regression.params(height, bust, waist, hips));
        const body::Measurements approx = regression.approximate(height, bust, waist, hips);
        const double body_ms = ms_since(t0);
        std::vector<TriMesh> meshes;
        fit::FitReport rep;
        {
          std::lock_guard<std::mutex> lock(g.mutex);
          t0 = Clock::now();
          rep = g.fitter->report(body, &approx, &meshes, only);
        }
        const double report_ms = ms_since(t0);
        Packet p;
        p.add("body.positions", positions_f32(body.skin.V));
        nlohmann::json maps;
        for (size_t i = 0; i < rep.sizes.size(); ++i) {
          const auto& s = rep.sizes[i];
          p.add(s.size + ".positions", positions_f32(meshes[i].V));
          const fit::FitMap m = fit::fit_map(s, map);
          p.add(s.size + ".values", Eigen::MatrixXf(m.values->cast<float>().transpose()));
          maps[s.size] = {{"vmax", m.vmax}, {"unit", m.unit}};
        }
        nlohmann::json head = {{"report", fit::to_json(rep)}, {"map", map}, {"maps", maps}};
        // The report's body_cm are the requested values: the regression's body meets them only
        // within its error (fit_body, 0.3 s, would meet them within 5 mm).
        head["body"] = {{"requested_cm", {{"height", 100 * height}, {"bust", 100 * bust}, {"waist", 100 * waist}, {"hips", 100 * hips}}},
                        {"method", "measurement regression (body/measurement_regression.hpp)"},
                        {"error_p95_cm", 100 * regression.error_p95()}};
        head["server_ms"] = {{"body", body_ms}, {"report", report_ms}, {"total", ms_since(t_start)}};
        res.set_content(p.finish(head), "application/octet-stream");
      } catch (const InputError& e) {
        reply_error(res, 400, e.what());
      } catch (const std::exception& e) {
        reply_error(res, 500, std::string("internal error: ") + e.what());
      }
    });
    svr.set_error_handler([](const httplib::Request&, httplib::Response& res) {
      if (res.body.empty()) res.set_content(nlohmann::json{{"error", "HTTP " + std::to_string(res.status)}}.dump(), "application/json");
    });
    std::signal(SIGTERM, on_signal);
    std::signal(SIGINT, on_signal);
    std::thread watcher([&] {
      while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(50));
      svr.stop();
    });
    if (!svr.bind_to_port(a->host, a->port)) {
      g_stop = true;
      watcher.join();
      throw Error("serve: cannot listen on " + a->host + ":" + std::to_string(a->port) + " (in use, or not an address of this machine)");
    }
    std::printf("serving http://%s:%d/ (garments:", a->host.c_str(), a->port);
    for (const auto& [name, g] : garments) std::printf(" %s", name.c_str());
    std::printf("); stop with Ctrl-C or SIGTERM\n");
    std::fflush(stdout);
    svr.listen_after_bind();
    g_stop = true;
    watcher.join();
    std::printf("stopped\n");
  });
}

}  // namespace vfit::app
