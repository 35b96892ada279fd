#include "vfit/core/mesh_io.hpp"

#include "vfit/core/atomic_file.hpp"
#include "vfit/core/error.hpp"

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <cctype>
#include <memory>
#include <sstream>

namespace vfit {
namespace fs = std::filesystem;

namespace {

std::string lower_extension(const fs::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

void require_known_extension(const fs::path& file) {
  const std::string ext = lower_extension(file);
  if (ext != ".obj" && ext != ".ply" && ext != ".glb")
    throw InputError(file, "unsupported mesh format '" + ext + "' (use .obj, .ply or .glb)");
}

}  // namespace

/// assimp 5.2 reads past the buffer (and crashes or hangs) on a PLY whose header is not
/// terminated or whose element counts are absurd: checked here before it sees the file.
void check_ply_header(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string line;
  if (!std::getline(in, line) || line.rfind("ply", 0) != 0) throw InputError(file, "not a PLY file (no 'ply' magic)");
  const auto size = fs::file_size(file);
  for (int n = 0; n < 1000 && std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line == "end_header") return;
    std::istringstream tok(line);
    std::string word, name;
    long long count = -1;
    if (!(tok >> word)) continue;
    if (word == "element") {
      if (!(tok >> name >> count) || count < 0 || static_cast<unsigned long long>(count) > size)
        throw InputError(file, "PLY header: '" + line + "': the element count must be a number no larger than the file");
    } else if (word == "property") {
      // The PLY scalar types, and "list <count type> <item type>" (a typo here hangs assimp).
      static const std::set<std::string> types = {"char", "uchar", "short", "ushort", "int", "uint", "float", "double",
                                                  "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};
      std::string t1, t2;
      tok >> t1;
      const bool ok = t1 == "list" ? (tok >> t1 >> t2 && types.count(t1) && types.count(t2)) : types.count(t1) > 0;
      if (!ok) throw InputError(file, "PLY header: '" + line + "': not a PLY property type");
    } else if (word != "format" && word != "comment" && word != "obj_info") {
      throw InputError(file, "PLY header: unknown line '" + line + "'");
    }
  }
  throw InputError(file, "PLY header has no end_header line");
}

TriMesh read_mesh(const fs::path& file) {
  require_known_extension(file);
  if (!fs::exists(file)) throw InputError(file, "no such file");
  if (lower_extension(file) == ".ply") check_ply_header(file);
  Assimp::Importer importer;
  // Drop normals/UVs before joining so that vertices are joined by position alone.
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS | aiComponent_TEXCOORDS |
                                                          aiComponent_COLORS | aiComponent_TANGENTS_AND_BITANGENTS);
  const aiScene* scene = importer.ReadFile(
      file.string(), aiProcess_ValidateDataStructure | aiProcess_RemoveComponent | aiProcess_JoinIdenticalVertices);
  // Validated first: a malformed file is refused, not post-processed. Polygons are split into
  // fans below rather than by aiProcess_Triangulate, whose assertion aborts the process on some
  // malformed PLY files (found by the reader fuzzing, tests/fuzz).
  if (!scene) throw InputError(file, std::string("cannot read mesh: ") + importer.GetErrorString());
  TriMesh mesh;
  Eigen::Index nv = 0, nf = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    nv += scene->mMeshes[m]->mNumVertices;
    for (unsigned f = 0; f < scene->mMeshes[m]->mNumFaces; ++f)
      nf += std::max<Eigen::Index>(0, static_cast<Eigen::Index>(scene->mMeshes[m]->mFaces[f].mNumIndices) - 2);
  }
  if (nv == 0 || nf == 0) throw InputError(file, "the file holds no triangles");
  mesh.V.resize(nv, 3);
  mesh.F.resize(nf, 3);
  Eigen::Index v0 = 0, f0 = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    for (unsigned i = 0; i < am->mNumVertices; ++i)
      mesh.V.row(v0 + i) << am->mVertices[i].x, am->mVertices[i].y, am->mVertices[i].z;
    Eigen::Index kept = 0;
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      // Points and lines carry no surface; a polygon becomes the fan (0, k, k+1), as assimp would.
      for (unsigned k = 1; k + 1 < face.mNumIndices; ++k) {
        const unsigned c[3] = {face.mIndices[0], face.mIndices[k], face.mIndices[k + 1]};
        for (int j = 0; j < 3; ++j) {
          if (c[j] >= am->mNumVertices) throw InputError(file, "a face refers to a vertex that does not exist");
          mesh.F(f0 + kept, j) = static_cast<int>(v0 + c[j]);
        }
        ++kept;
      }
    }
    v0 += am->mNumVertices;
    f0 += kept;
  }
  mesh.F.conservativeResize(f0, 3);
  if (f0 == 0) throw InputError(file, "the file holds no triangles");
  check_mesh(mesh, file.string());
  return mesh;
}

TriMesh read_mesh_like(const fs::path& file, const RowMatrixX3i& ref, int num_vertices, const std::string& what) {
  const TriMesh raw = read_mesh(file);
  if (raw.F.rows() != ref.rows()) {
    std::ostringstream msg;
    msg << "wrong topology: " << raw.F.rows() << " triangles, " << raw.V.rows() << " vertices; "
        << what << " has " << ref.rows() << " triangles, " << num_vertices << " vertices";
    throw InputError(file, msg.str());
  }
  TriMesh out;
  out.F = ref;
  out.V.resize(num_vertices, 3);
  std::vector<int> source(num_vertices, -1);
  for (Eigen::Index f = 0; f < ref.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int r = ref(f, k), s = raw.F(f, k);
      if (source[r] < 0) {
        source[r] = s;
        out.V.row(r) = raw.V.row(s);
      } else if (source[r] != s && (raw.V.row(source[r]) - raw.V.row(s)).norm() > 1e-9) {
        std::ostringstream msg;
        msg << "wrong topology: the faces do not match " << what << " (face " << f << " corner " << k << ")";
        throw InputError(file, msg.str());
      }
    }
  for (int i = 0; i < num_vertices; ++i)
    if (source[i] < 0) throw InputError(file, "wrong topology: vertex " + std::to_string(i) + " of " + what + " is unused");
  return out;
}

void write_mesh(const fs::path& file, const TriMesh& mesh) { write_mesh(file, mesh, RowMatrixX3d()); }

void write_mesh(const fs::path& file, const TriMesh& mesh, const RowMatrixX3d& colors) {
  require_known_extension(file);
  if (colors.rows() > 0) {
    if (colors.rows() != mesh.V.rows())
      throw InputError(file, std::to_string(colors.rows()) + " vertex colours for " + std::to_string(mesh.V.rows()) + " vertices");
    if (lower_extension(file) == ".obj") throw InputError(file, "OBJ files hold no vertex colours (use .glb or .ply)");
    check_finite(colors, "vertex colours for " + file.string());
  }
  check_mesh(mesh, "mesh to write to " + file.string());
  const std::string ext = lower_extension(file);
  const char* format = ext == ".obj" ? "objnomtl" : ext == ".ply" ? "plyb" : "glb2";

  aiScene scene;
  scene.mRootNode = new aiNode();
  scene.mMaterials = new aiMaterial*[1]{new aiMaterial()};
  scene.mNumMaterials = 1;
  scene.mMeshes = new aiMesh*[1]{new aiMesh()};
  scene.mNumMeshes = 1;
  scene.mRootNode->mMeshes = new unsigned[1]{0};
  scene.mRootNode->mNumMeshes = 1;
  aiMesh* am = scene.mMeshes[0];
  am->mMaterialIndex = 0;
  am->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  am->mNumVertices = static_cast<unsigned>(mesh.V.rows());
  am->mVertices = new aiVector3D[am->mNumVertices];
  for (unsigned i = 0; i < am->mNumVertices; ++i)
    am->mVertices[i] = aiVector3D(static_cast<ai_real>(mesh.V(i, 0)), static_cast<ai_real>(mesh.V(i, 1)),
                                  static_cast<ai_real>(mesh.V(i, 2)));
  if (colors.rows() > 0) {
    am->mColors[0] = new aiColor4D[am->mNumVertices];
    for (unsigned i = 0; i < am->mNumVertices; ++i)
      am->mColors[0][i] = aiColor4D(static_cast<ai_real>(colors(i, 0)), static_cast<ai_real>(colors(i, 1)),
                                    static_cast<ai_real>(colors(i, 2)), 1);
  }
  am->mNumFaces = static_cast<unsigned>(mesh.F.rows());
  am->mFaces = new aiFace[am->mNumFaces];
  for (unsigned f = 0; f < am->mNumFaces; ++f) {
    am->mFaces[f].mNumIndices = 3;
    am->mFaces[f].mIndices = new unsigned[3];
    for (int k = 0; k < 3; ++k) am->mFaces[f].mIndices[k] = static_cast<unsigned>(mesh.F(f, k));
  }
  atomic_write(file, [&](const fs::path& tmp) {
    Assimp::Exporter exporter;
    if (exporter.Export(&scene, format, tmp.string()) != AI_SUCCESS)
      throw IoError(file, std::string("cannot write mesh: ") + exporter.GetErrorString());
  });
}

}  // namespace vfit
