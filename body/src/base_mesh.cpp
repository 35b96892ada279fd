#include "vfit/body/base_mesh.hpp"

#include "vfit/core/error.hpp"

#include <tiny_obj_loader.h>

#include <algorithm>

namespace vfit::body {

BaseMesh read_base_mesh(const std::filesystem::path& file) {
  tinyobj::ObjReaderConfig config;
  config.triangulate = false;
  config.vertex_color = false;
  tinyobj::ObjReader reader;
  if (!reader.ParseFromFile(file.string(), config))
    throw InputError(file, "cannot read base mesh: " + reader.Error());
  const auto& attrib = reader.GetAttrib();
  BaseMesh base;
  const int nv = static_cast<int>(attrib.vertices.size() / 3);
  base.V.resize(nv, 3);
  for (int i = 0; i < nv; ++i) base.V.row(i) << attrib.vertices[3 * i], attrib.vertices[3 * i + 1], attrib.vertices[3 * i + 2];
  std::vector<std::array<int, 4>> quads;
  for (const auto& shape : reader.GetShapes()) {
    const auto& m = shape.mesh;
    if (shape.name == "body") {
      size_t offset = 0;
      for (size_t f = 0; f < m.num_face_vertices.size(); ++f) {
        if (m.num_face_vertices[f] != 4) throw InputError(file, "the body group must be made of quads");
        quads.push_back({m.indices[offset].vertex_index, m.indices[offset + 1].vertex_index,
                         m.indices[offset + 2].vertex_index, m.indices[offset + 3].vertex_index});
        offset += 4;
      }
    } else if (shape.name.rfind("joint-", 0) == 0) {
      auto& list = base.joint_vertices[shape.name.substr(6)];
      for (const auto& idx : m.indices) list.push_back(idx.vertex_index);
      std::sort(list.begin(), list.end());
      list.erase(std::unique(list.begin(), list.end()), list.end());
    }
  }
  base.skin_quads.resize(quads.size(), 4);
  int max_index = -1;
  for (size_t q = 0; q < quads.size(); ++q)
    for (int k = 0; k < 4; ++k) {
      base.skin_quads(q, k) = quads[q][k];
      max_index = std::max(max_index, quads[q][k]);
    }
  if (quads.empty() || max_index != kSkinVertices - 1)
    throw InputError(file, "not the hm08 base mesh: the body group must use vertices 0.." +
                               std::to_string(kSkinVertices - 1));
  return base;
}

}  // namespace vfit::body
