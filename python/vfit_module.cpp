// The `vfit` Python module (pybind11): bodies, rules, prediction, refinement, fit reports, drapes
// and drape datasets, with numpy arrays in and out. Inputs are read in place when they are
// C-contiguous float64 (else converted once); outputs are moved into numpy arrays, not copied.
#include "vfit/body/body_shape.hpp"
#include "vfit/body/body_fit.hpp"
#include "vfit/body/body_model.hpp"
#include "vfit/body/measurements.hpp"
#include "vfit/core/error.hpp"
#include "vfit/core/garment_rest.hpp"
#include "vfit/core/paths.hpp"
#include "vfit/learn/rule.hpp"
#include "vfit/pipeline/drape_dataset.hpp"
#include "vfit/pipeline/fit_sizes.hpp"
#include "vfit/refine/refiner.hpp"
#include "vfit/sim/drape.hpp"
#include "vfit/sim/garment.hpp"

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <optional>

namespace py = pybind11;
using namespace vfit;

namespace {

using CRef3d = Eigen::Ref<const RowMatrixX3d>;

py::object json_to_python(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

/// The arrays a rule is made of, named as in docs/rule-npz.md (copies: a rule is small).
py::dict rule_arrays(const learn::Rule& r) {
  py::dict d;
  d["body_mean"] = r.body_pca.mean;
  d["body_basis"] = r.body_pca.basis;
  d["garment_mean"] = r.garment_pca.mean;
  d["garment_basis"] = r.garment_pca.basis;
  d["body_scale_mean"] = r.body_scale.mean;
  d["body_scale_scale"] = r.body_scale.scale;
  d["garment_scale_mean"] = r.garment_scale.mean;
  d["garment_scale_scale"] = r.garment_scale.scale;
  d["W1"] = r.net.W1;
  d["b1"] = r.net.b1;
  d["W2"] = r.net.W2;
  d["b2"] = r.net.b2;
  d["W0"] = r.net.W0.size() ? Eigen::MatrixXd(r.net.W0) : Eigen::MatrixXd(r.net.outputs(), 0);
  d["faces"] = r.garment_faces;
  return d;
}

body::Body body_from_arrays(const CRef3d& vertices, const std::map<std::string, Eigen::Vector3d>& joints) {
  body::Body b;
  b.skin.V = vertices;
  b.skin.F = body::BodyModel::shipped().faces();
  b.joints = joints;
  if (b.skin.num_vertices() != body::BodyModel::shipped().num_vertices())
    throw InputError("a vfit body has " + std::to_string(body::BodyModel::shipped().num_vertices()) + " vertices, not " +
                     std::to_string(b.skin.num_vertices()));
  check_mesh(b.skin, "body");
  return b;
}

}  // namespace

PYBIND11_MODULE(vfit, m) {
  m.doc() = "vfit: learned garment simulation for virtual fitting (bodies, rules, prediction, refinement, fit reports, drapes).";
  // Registered base first: pybind11 tries the latest registration first, so InputError (bad input,
  // a ValueError) is matched before its base Error (a RuntimeError).
  py::register_exception<Error>(m, "Error", PyExc_RuntimeError);
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  m.def("version", &version_string, "The vfit version and git revision.");
  m.def("data_dir", [] { return data_dir(); }, "Where the shipped data is read from.");
  m.def("pattern_dir", [] { return pattern_dir(); }, "Where the shipped patterns are read from.");

  py::class_<body::Body>(m, "Body", "A vfit body: skin (13,380 vertices, metres) and joints.")
      .def_property_readonly(
          "vertices", [](const body::Body& b) -> const RowMatrixX3d& { return b.skin.V; }, py::return_value_policy::reference_internal,
          "#V×3 float64 positions, m (a view, no copy)")
      .def_property_readonly(
          "faces", [](const body::Body& b) -> const RowMatrixX3i& { return b.skin.F; }, py::return_value_policy::reference_internal,
          "#F×3 int32 faces (a view)")
      .def_readonly("joints", &body::Body::joints, "joint name → (3,) position, m")
      .def("measurements", [](const body::Body& b) { return json_to_python(body::to_json_cm(body::measure(b))); },
           "Tape measurements in cm (height, bust, underbust, waist, hips, …).");
  m.def(
      "body",
      [](const py::kwargs& sliders) {
        nlohmann::json j = nlohmann::json::object();
        for (const auto& [k, v] : sliders) {
          const std::string key = py::cast<std::string>(k);
          if (py::isinstance<py::dict>(v)) {  // measure={"bust-circ": …}: the measurement sliders
            nlohmann::json& m = j[key] = nlohmann::json::object();
            for (const auto& [mk, mv] : py::cast<py::dict>(v)) m[py::cast<std::string>(mk)] = py::cast<double>(mv);
          } else {
            j[key] = py::cast<double>(v);
          }
        }
        return body::BodyModel::shipped().build(body::body_params_from_json(j));
      },
      "A body from the model's sliders (age, weight, height, …, each in [0, 1]; the measurement sliders as "
      "measure={'bust-circ': …, 'waist-circ': …, 'hips-circ': …}, in [-1, 1], as in a body sidecar's \"sliders\").");
  m.def(
      "body_from_measurements",
      [](std::optional<double> height, std::optional<double> bust, std::optional<double> waist, std::optional<double> hips) {
        body::FitTargets t{height, bust, waist, hips};
        return body::fit_body(t).body;
      },
      py::arg("height") = py::none(), py::arg("bust") = py::none(), py::arg("waist") = py::none(), py::arg("hips") = py::none(),
      "A body fitted to tape measurements in metres (raises ValueError outside the model's range).");
  m.def("read_body", [](const std::filesystem::path& file) { return body::read_body(file); },
        "A body from a file written by `vfit body` / `vfit bodies` (with its sidecar's joints).");
  m.def("make_body", &body_from_arrays, py::arg("vertices"), py::arg("joints"),
        "A body from positions (#V×3, vfit topology) and joints.");

  py::class_<learn::Rule>(m, "Rule", "A garment size's learned deformation rule (vfit train).")
      .def(py::init([](const std::filesystem::path& f) { return learn::read_rule(f); }), py::arg("file"))
      .def_readonly("garment", &learn::Rule::garment)
      .def_readonly("size", &learn::Rule::size)
      .def_property_readonly(
          "faces", [](const learn::Rule& r) -> const RowMatrixX3i& { return r.garment_faces; }, py::return_value_policy::reference_internal)
      .def_property_readonly("garment_vertices", &learn::Rule::garment_vertices)
      .def_property_readonly("body_vertices", &learn::Rule::body_vertices)
      .def(
          "predict", [](const learn::Rule& r, const CRef3d& body) { return r.predict(RowMatrixX3d(body)); }, py::arg("body_vertices"),
          "Garment positions (#Vg×3, m) for body positions (#Vb×3, m).")
      .def("arrays", &rule_arrays, "The rule's arrays (PCA bases and means, scalers, MLP weights, faces) as a dict of numpy arrays.");
  m.def(
      "export_rule_npz",
      [](const std::filesystem::path& rule_file, const std::filesystem::path& npz) {
        const learn::Rule r = learn::read_rule(rule_file);
        py::dict arrays = rule_arrays(r);
        const nlohmann::json header = {{"format", "vfit-rule-npz"}, {"version", 1}, {"garment", r.garment}, {"size", r.size},
                                       {"source", rule_file.filename().string()}, {"source_fnv1a64", file_hash(rule_file)},
                                       {"body_vertices", r.body_vertices()}, {"garment_vertices", r.garment_vertices()}};
        arrays["header"] = py::str(header.dump());
        // Written beside the target, then renamed: no partial file.
        const std::filesystem::path tmp = npz.string() + ".tmp.npz";
        py::module_::import("numpy").attr("savez")(py::str(tmp.string()), **arrays);
        std::filesystem::rename(tmp, npz);
      },
      py::arg("rule_file"), py::arg("npz_file"),
      "Writes the rule as an .npz readable by numpy alone (docs/rule-npz.md has a reference predictor).");

  py::class_<refine::Refiner>(m, "Refiner", "DRAPE-style interpenetration removal for one garment topology.")
      .def(py::init([](const RowMatrixX3i& faces, double clearance, double w_penetration, double w_smoothness, double w_damping,
                       int iterations, bool edge_points, double point_clearance, bool body_points) {
             refine::RefineOptions o;
             o.clearance = clearance;
             o.w_penetration = w_penetration;
             o.w_smoothness = w_smoothness;
             o.w_damping = w_damping;
             o.iterations = iterations;
             o.edge_points = edge_points;
             o.point_clearance = point_clearance;
             o.body_points = body_points;
             return refine::Refiner(faces, body::BodyModel::shipped().faces(), o);
           }),
           py::arg("garment_faces"), py::arg("clearance") = refine::RefineOptions{}.clearance,
           py::arg("w_penetration") = refine::RefineOptions{}.w_penetration,
           py::arg("w_smoothness") = refine::RefineOptions{}.w_smoothness, py::arg("w_damping") = refine::RefineOptions{}.w_damping,
           py::arg("iterations") = refine::RefineOptions{}.iterations, py::arg("edge_points") = refine::RefineOptions{}.edge_points,
           py::arg("point_clearance") = refine::RefineOptions{}.point_clearance,
           py::arg("body_points") = refine::RefineOptions{}.body_points,
           "The refiner of one garment topology (RefineOptions: clearance in m, the three weights of DRAPE's energy, "
           "least-squares solves, contact points on the edge midpoints too and their clearance in m, body vertices "
           "held that clearance below the garment's faces).")
      .def(
          "refine",
          [](refine::Refiner& r, const CRef3d& body, const CRef3d& garment) {
            auto res = r.refine(RowMatrixX3d(body), RowMatrixX3d(garment));
            return py::make_tuple(std::move(res.garment), res.inside_before, res.inside_after);
          },
          py::arg("body_vertices"), py::arg("garment_vertices"),
          "(refined positions, vertices inside the body before, after).");

  py::class_<pipeline::SizeFitter>(m, "SizeFitter", "Fit reports of every size of a garment, from a rules folder.")
      .def(py::init([](const std::filesystem::path& rules, const std::string& garment) {
             return std::make_unique<pipeline::SizeFitter>(pipeline::load_size_rules(rules, garment), fit::load_thresholds());
           }),
           py::arg("rules_dir"), py::arg("garment"))
      .def(
          "report", [](pipeline::SizeFitter& f, const body::Body& b) { return json_to_python(fit::to_json(f.report(b))); }, py::arg("body"),
          "The fit report as a dict (what fit.json holds).");

  m.def(
      "drape",
      [](const std::filesystem::path& pattern, const std::string& size, const body::Body& b, double edge_cm) {
        py::gil_scoped_release release;
        const sim::Garment g = sim::make_garment(pattern, size, edge_cm / 100);
        sim::DrapeResult r = sim::drape(g, body::body_shape(b));
        py::gil_scoped_acquire acquire;
        py::dict d;
        d["vertices"] = std::move(r.garment.V);
        d["faces"] = std::move(r.garment.F);
        d["converged"] = r.converged;
        d["penetrations"] = r.penetrations;
        d["wall_time_s"] = r.wall_time;
        return d;
      },
      py::arg("pattern"), py::arg("size"), py::arg("body"), py::arg("edge_cm") = 5.0,
      "PBS drape of one garment size on a body from scratch (sewing, then draping to rest).");

  m.def(
      "read_dataset",
      [](const std::filesystem::path& dir) {
        pipeline::DrapeDataset d = pipeline::read_drape_dataset(dir);
        py::dict out;
        py::list ids, splits, classes;
        for (const auto& r : d.rows) {
          ids.append(r.id);
          splits.append(r.split);
          classes.append(r.size_class);
        }
        out["ids"] = ids;
        out["splits"] = splits;
        out["classes"] = classes;
        out["garments"] = std::move(d.garments);
        out["bodies"] = std::move(d.bodies);
        out["faces"] = std::move(d.faces);
        out["garment"] = json_to_python(d.garment);
        return out;
      },
      py::arg("dir"),
      "A drape dataset (vfit dataset): ids, splits, classes, garments (N×3#V), bodies (N×3#Vb), faces, garment.json.");
}
