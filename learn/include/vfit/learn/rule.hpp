#pragma once
/// \file rule.hpp
/// A garment deformation rule: body → draped garment for one garment size. It holds the body
/// PCA (20 components in the study), the garment PCA (10), the standardisation of both
/// coefficient sets, the MLP between them and the garment topology.
///
/// File format (binary, little-endian, version 3; versions 1 (without the network's skip-layer
/// weights) and 2 (without the garment's rest shape) are still read): the magic "VFITRULE", u32 version, then
/// length-prefixed fields (strings: u64 length + bytes; arrays: u64 rows, u64 cols + doubles or
/// i32), and last a u64 FNV-1a checksum of every byte before it. A truncated file, a checksum
/// mismatch, a wrong magic or version, or inconsistent dimensions are rejected with InputError
/// naming the file. Writes are atomic.
#include "vfit/core/garment_rest.hpp"
#include "vfit/core/mesh.hpp"
#include "vfit/learn/mlp.hpp"
#include "vfit/learn/pca.hpp"
#include "vfit/learn/standardizer.hpp"

#include <filesystem>
#include <memory>
#include <string>

namespace vfit::learn {

struct Rule {
  std::string garment, size;
  Pca body_pca, garment_pca;
  Standardizer body_scale, garment_scale;
  Mlp net;
  RowMatrixX3i garment_faces;
  /// The garment's flat pattern shape, fabric and features, for fit reports (empty in rules of
  /// version 1 and 2).
  GarmentRest garment_rest;

  /// Single-precision copies of the PCA bases that predict() reads: prediction is memory-bound
  /// (the two bases are ~11 MB at the study's resolutions), and floats halve the traffic; the
  /// body is centred and the garment mean added in double, so the result stays within about
  /// 1e-7 m of the double-precision path. Built by prepare() (read_rule and training call it);
  /// without them predict() computes in double. Shared, immutable: copies of a rule share them.
  struct Fast {
    Eigen::MatrixXf body_basis, garment_basis;
  };
  std::shared_ptr<const Fast> fast;
  /// (Re)builds `fast`; call after changing the PCAs.
  void prepare();

  int body_vertices() const { return body_pca.dimension() / 3; }
  int garment_vertices() const { return garment_pca.dimension() / 3; }
  /// Garment positions (#Vg × 3, m) for a body (#Vb × 3, m, the rule's body topology). Throws
  /// InputError for a body of another vertex count or non-finite positions.
  RowMatrixX3d predict(const RowMatrixX3d& body) const;
  /// Checks the internal dimensions agree; throws InputError("<what>: …").
  void validate(const std::string& what) const;
};

void write_rule(const std::filesystem::path& file, const Rule& rule);
Rule read_rule(const std::filesystem::path& file);

}  // namespace vfit::learn
