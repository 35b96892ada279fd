#pragma once
/// \file body_model.hpp
/// The parametric female body: MakeHuman's macro blend on the hm08 base mesh.
///
/// Blend rule (MakeHuman 1.x `human.py` / `humanmodifier.py`, documented in
/// `data/makehuman/README.md`): X = X_base + Σ_t w_t·D_t, where each target's weight w_t is the
/// product of the per-variable weights of the tokens in its file name (female, young/old,
/// min/average/max muscle and weight, min/max height, ideal/uncommon proportions, cup and
/// firmness, the ethnic group), and measurement targets have weight max(0, ±s).
///
/// Output convention: the skin only (vertices 0..13379), triangulated, in metres, +Y up, +Z
/// forward, feet on the ground plane y = 0, centred at x = z = 0 on the pelvis joint; the same
/// vertex order and faces for every body.
#include "vfit/body/base_mesh.hpp"
#include "vfit/body/body_params.hpp"
#include "vfit/body/target.hpp"
#include "vfit/core/mesh.hpp"

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace vfit::body {

/// Coarse body regions, one label per skin vertex (nearest bone segment of the rest skeleton).
enum class BodyPart : int { Torso = 0, Head = 1, LeftArm = 2, RightArm = 3, LeftLeg = 4, RightLeg = 5 };

/// A built body: its skin and the joint centres (metres, same frame as the skin).
struct Body {
  TriMesh skin;                                  ///< 13,380 vertices, 26,756 triangles
  std::map<std::string, Eigen::Vector3d> joints; ///< e.g. "l-shoulder", "neck", "pelvis"
  const Eigen::Vector3d& joint(const std::string& name) const;
};

/// The same body moved rigidly by `d` (m): skin and joints.
Body translated(Body body, const Eigen::Vector3d& d);

class BodyModel {
public:
  /// Loads base.obj and every target below `makehuman_dir` (default: data_dir()/makehuman).
  /// Throws InputError naming the offending file.
  explicit BodyModel(const std::filesystem::path& makehuman_dir);
  /// The model from the shipped assets.
  static const BodyModel& shipped();

  /// Builds the body for `params` (validated first).
  Body build(const BodyParams& params) const;
  /// The blended base-mesh positions (all vertices, decimetres, MakeHuman frame), for tests.
  RowMatrixX3d blend_raw(const BodyParams& params) const;
  /// Every target's weight for `params`, parallel to `target_names()`.
  std::vector<double> target_weights(const BodyParams& params) const;
  const std::vector<std::string>& target_names() const { return m_names; }

  /// The skin faces shared by every body (#F×3).
  const RowMatrixX3i& faces() const { return m_faces; }
  int num_vertices() const { return kSkinVertices; }
  /// One label per skin vertex.
  const std::vector<BodyPart>& parts() const { return m_parts; }
  const BaseMesh& base() const { return m_base; }
  /// Skin vertices that the breast-size target moves (by over 40 % of its largest offset): the
  /// breast region, whose lower edge is the inframammary fold (the underbust level).
  const std::vector<int>& breast_vertices() const { return m_breast; }

private:
  struct Entry {
    std::vector<std::string> tokens;  // macro tokens, or {"measure", name, "incr"/"decr"}
    Target target;
  };
  Body to_body(const RowMatrixX3d& raw) const;
  BaseMesh m_base;
  RowMatrixX3i m_faces;
  std::vector<std::string> m_names;
  std::vector<Entry> m_entries;
  std::vector<BodyPart> m_parts;
  std::vector<int> m_breast;
};

/// Reads a body mesh file (OBJ/PLY/GLB) that must have the vfit body topology; the joints are
/// not in the file and are left empty. Throws InputError for a wrong topology.
TriMesh read_body_mesh(const std::filesystem::path& file, const BodyModel& model = BodyModel::shipped());

/// Joint positions {"name": [x, y, z]} in metres, each checked (within ±10 m, at most 256
/// joints; json_fields.hpp), as the body sidecars and manifests write them.
std::map<std::string, Eigen::Vector3d> joints_from_json(const JsonFields& j);

/// Reads a body file with its joints from the sidecar that `vfit body` / `vfit bodies` write
/// (FILE.json, "joints_m"). Throws InputError naming the file for a wrong topology or a missing
/// sidecar or joints.
Body read_body(const std::filesystem::path& file, const BodyModel& model = BodyModel::shipped());

}  // namespace vfit::body
