#include "vfit/body/body_model.hpp"

#include "vfit/core/error.hpp"
#include "vfit/core/json_fields.hpp"
#include "vfit/core/mesh_io.hpp"
#include "vfit/core/paths.hpp"
#include "vfit/core/sidecar.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace vfit::body {
namespace fs = std::filesystem;

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep)) out.push_back(item);
  return out;
}

/// The per-token weights of MakeHuman's macro modifiers for `p` (female only, adult ages).
std::map<std::string, double> token_values(const BodyParams& p) {
  std::map<std::string, double> v;
  auto three = [&](const std::string& suffix, double x, const char* lo, const char* mid, const char* hi) {
    const double mx = std::max(0.0, 2 * x - 1), mn = std::max(0.0, 1 - 2 * x);
    v[std::string(lo) + suffix] = mn;
    v[std::string(mid) + suffix] = 1 - mx - mn;
    v[std::string(hi) + suffix] = mx;
  };
  v["female"] = 1.0;
  v["universal"] = 1.0;
  const double old = 2 * p.age - 1;
  v["old"] = old;
  v["young"] = 1 - old;
  three("muscle", p.muscle, "min", "average", "max");
  three("weight", p.weight, "min", "average", "max");
  three("height", p.height, "min", "average", "max");
  three("cup", p.breast_size, "min", "average", "max");
  three("firmness", p.breast_firmness, "min", "average", "max");
  three("proportions", p.proportions, "uncommon", "regular", "ideal");
  const double sum = p.african + p.asian + p.caucasian;
  v["african"] = p.african / sum;
  v["asian"] = p.asian / sum;
  v["caucasian"] = p.caucasian / sum;
  return v;
}

/// Bone segments of the rest skeleton (joint names) with the body part they belong to.
struct Bone {
  const char* a;
  const char* b;
  BodyPart part;
};
constexpr Bone kBones[] = {
    {"pelvis", "spine-3", BodyPart::Torso},          {"spine-3", "spine-1", BodyPart::Torso},
    {"spine-1", "neck", BodyPart::Torso},            {"l-clavicle", "spine-1", BodyPart::Torso},
    {"r-clavicle", "spine-1", BodyPart::Torso},      {"l-upper-leg", "pelvis", BodyPart::Torso},
    {"r-upper-leg", "pelvis", BodyPart::Torso},      {"neck", "head", BodyPart::Head},
    {"head", "head-2", BodyPart::Head},              {"l-shoulder", "l-elbow", BodyPart::LeftArm},
    {"l-elbow", "l-hand", BodyPart::LeftArm},        {"l-hand", "l-finger-3-4", BodyPart::LeftArm},
    {"r-shoulder", "r-elbow", BodyPart::RightArm},   {"r-elbow", "r-hand", BodyPart::RightArm},
    {"r-hand", "r-finger-3-4", BodyPart::RightArm},  {"l-upper-leg", "l-knee", BodyPart::LeftLeg},
    {"l-knee", "l-ankle", BodyPart::LeftLeg},        {"l-ankle", "l-toe-3-1", BodyPart::LeftLeg},
    {"r-upper-leg", "r-knee", BodyPart::RightLeg},   {"r-knee", "r-ankle", BodyPart::RightLeg},
    {"r-ankle", "r-toe-3-1", BodyPart::RightLeg},
};

double point_segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

}  // namespace

const Eigen::Vector3d& Body::joint(const std::string& name) const {
  auto it = joints.find(name);
  if (it == joints.end()) throw InputError("the body has no joint '" + name + "'");
  return it->second;
}

BodyModel::BodyModel(const fs::path& dir) {
  m_base = read_base_mesh(dir / "3dobjs" / "base.obj");
  m_faces = triangulate_quads(m_base.skin_quads);
  const int nv = static_cast<int>(m_base.V.rows());
  const fs::path targets = dir / "targets";
  if (!fs::is_directory(targets)) throw InputError(targets, "no targets folder");
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(targets))
    if (e.is_regular_file() && e.path().extension() == ".target") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    const std::string stem = f.stem().string();
    Entry entry;
    if (stem.rfind("measure-", 0) == 0) {
      const auto dash = stem.rfind('-');
      const std::string name = stem.substr(8, dash - 8), dir_token = stem.substr(dash + 1);
      if (dir_token != "incr" && dir_token != "decr") throw InputError(f, "a measure target must end in -incr or -decr");
      BodyParams::measure_index(name);  // throws on an unknown slider
      entry.tokens = {"measure", name, dir_token};
    } else {
      entry.tokens = split(stem, '-');
      if (std::find(entry.tokens.begin(), entry.tokens.end(), "female") == entry.tokens.end())
        continue;  // only the female model is built
    }
    entry.target = read_target(f, nv);
    m_names.push_back(fs::relative(f, targets).string());
    m_entries.push_back(std::move(entry));
  }
  // Validate the tokens once, so that a misnamed file fails at load time, not at build time.
  const auto values = token_values(BodyParams{});
  for (size_t i = 0; i < m_entries.size(); ++i)
    if (m_entries[i].tokens[0] != "measure")
      for (const auto& t : m_entries[i].tokens)
        if (!values.count(t)) throw InputError(targets / m_names[i], "unknown token '" + t + "' in the target name");

  // The breast region, from the maximum-cup target of the average body.
  for (size_t i = 0; i < m_entries.size(); ++i) {
    if (m_names[i].find("female-young-averagemuscle-averageweight-maxcup-averagefirmness") == std::string::npos) continue;
    const Target& t = m_entries[i].target;
    const float max_norm = t.offset.rowwise().norm().maxCoeff();
    for (size_t k = 0; k < t.index.size(); ++k)
      if (t.index[k] < kSkinVertices && t.offset.row(k).norm() > 0.4f * max_norm) m_breast.push_back(t.index[k]);
  }
  if (m_breast.empty()) throw InputError(targets, "the breast-size target (maxcup-averagefirmness) is missing");

  // Body-part labels from the base mesh's rest skeleton.
  std::map<std::string, Eigen::Vector3d> joints;
  for (const auto& [name, idx] : m_base.joint_vertices) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int i : idx) c += m_base.V.row(i).transpose();
    joints[name] = c / double(idx.size());
  }
  m_parts.resize(kSkinVertices);
  for (int i = 0; i < kSkinVertices; ++i) {
    const Eigen::Vector3d p = m_base.V.row(i).transpose();
    double best = std::numeric_limits<double>::infinity();
    for (const auto& bone : kBones) {
      const double d = point_segment_distance(p, joints.at(bone.a), joints.at(bone.b));
      if (d < best) {
        best = d;
        m_parts[i] = bone.part;
      }
    }
  }
}

const BodyModel& BodyModel::shipped() {
  static const BodyModel model(data_dir() / "makehuman");
  return model;
}

std::vector<double> BodyModel::target_weights(const BodyParams& p) const {
  p.validate();
  const auto values = token_values(p);
  std::vector<double> w(m_entries.size());
  for (size_t i = 0; i < m_entries.size(); ++i) {
    const auto& tk = m_entries[i].tokens;
    if (tk[0] == "measure") {
      const double s = p.measure[BodyParams::measure_index(tk[1])];
      w[i] = tk[2] == "incr" ? std::max(0.0, s) : std::max(0.0, -s);
    } else {
      double prod = 1.0;
      for (const auto& t : tk) prod *= values.at(t);
      w[i] = prod;
    }
  }
  return w;
}

RowMatrixX3d BodyModel::blend_raw(const BodyParams& p) const {
  const auto w = target_weights(p);
  RowMatrixX3d X = m_base.V;
  for (size_t i = 0; i < m_entries.size(); ++i) {
    if (w[i] == 0.0) continue;
    const Target& t = m_entries[i].target;
    for (size_t k = 0; k < t.index.size(); ++k) X.row(t.index[k]) += w[i] * t.offset.row(k).cast<double>();
  }
  return X;
}

Body BodyModel::to_body(const RowMatrixX3d& raw) const {
  Body body;
  for (const auto& [name, idx] : m_base.joint_vertices) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int i : idx) c += raw.row(i).transpose();
    body.joints[name] = 0.1 * c / double(idx.size());
  }
  body.skin.V = 0.1 * raw.topRows(kSkinVertices);
  body.skin.F = m_faces;
  const double floor = body.skin.V.col(1).minCoeff();
  const Eigen::Vector3d pelvis = body.joints.at("pelvis");
  const Eigen::RowVector3d shift(-pelvis.x(), -floor, -pelvis.z());
  body.skin.V.rowwise() += shift;
  for (auto& [name, c] : body.joints) c += shift.transpose();
  return body;
}

Body BodyModel::build(const BodyParams& p) const { return to_body(blend_raw(p)); }

TriMesh read_body_mesh(const fs::path& file, const BodyModel& model) {
  return read_mesh_like(file, model.faces(), model.num_vertices(), "the vfit body (hm08 skin)");
}

std::map<std::string, Eigen::Vector3d> joints_from_json(const JsonFields& j) {
  std::map<std::string, Eigen::Vector3d> joints;
  for (const std::string& name : j.keys(256)) joints[name] = j.at(name).vec3(-10, 10, "m");
  return joints;
}

Body read_body(const fs::path& file, const BodyModel& model) {
  Body b;
  b.skin = read_body_mesh(file, model);
  const auto side = sidecar_path(file);
  if (!fs::exists(side))
    throw InputError(file, "no sidecar " + side.filename().string() +
                               " with the joint positions (make bodies with 'vfit body' or 'vfit bodies')");
  const auto j = read_json(side);
  b.joints = joints_from_json(JsonFields(j, side).at("joints_m"));
  return b;
}

Body translated(Body b, const Eigen::Vector3d& d) {
  b.skin.V.rowwise() += d.transpose();
  for (auto& [name, j] : b.joints) j += d;
  return b;
}

}  // namespace vfit::body
