#pragma once
/// \file mesh_io.hpp
/// Reading and writing triangle meshes (OBJ, PLY, glTF binary .glb) through assimp.
///
/// Units: files hold metres, as vfit meshes do; nothing is rescaled.
///
/// Vertex order: assimp does not keep a file's vertex order (it rebuilds vertices from face
/// corners), but it keeps the order of faces and of corners within a face. Every vfit body and
/// garment has a fixed vertex order shared by all its instances, so meshes of a known topology
/// are read with `read_mesh_like`, which maps the file's faces onto the reference faces and so
/// restores the reference vertex order — and rejects a mesh of another topology.
#include "vfit/core/mesh.hpp"

#include <filesystem>

namespace vfit {

/// Reads a triangle mesh (polygons are triangulated, all meshes in the file concatenated,
/// identical vertices joined). Throws InputError naming the file when it cannot be parsed, is
/// empty, or holds non-finite coordinates.
TriMesh read_mesh(const std::filesystem::path& file);

/// Reads a mesh that must have the topology `reference_faces` (same faces in the same order,
/// #V = `num_vertices`) and returns it in the reference vertex order, with F = reference_faces.
/// Throws InputError naming the file and the mismatch otherwise. `what` names the expected
/// topology in the message (e.g. "the vfit body (hm08 skin)").
TriMesh read_mesh_like(const std::filesystem::path& file, const RowMatrixX3i& reference_faces,
                       int num_vertices, const std::string& what);

/// Writes a mesh, choosing the format from the extension (.obj, .ply, .glb). The write is
/// atomic. Throws InputError for an unknown extension or non-finite positions, IoError on
/// failure.
void write_mesh(const std::filesystem::path& file, const TriMesh& mesh);
/// The same with per-vertex colours (#V×3, each in [0, 1]), written as the vertex colours of
/// the format (glTF COLOR_0, PLY red/green/blue); OBJ has none and refuses them.
void write_mesh(const std::filesystem::path& file, const TriMesh& mesh, const RowMatrixX3d& colors);

}  // namespace vfit
