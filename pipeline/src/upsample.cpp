#include "vfit/pipeline/upsample.hpp"

#include "vfit/core/error.hpp"
#include "vfit/sim/garment.hpp"


namespace vfit::pipeline {

std::optional<Eigen::SparseMatrix<double>> two_level_space(const learn::Rule& rule, const sim::Garment& coarse, const sim::Garment& own) {
  const bool own_mesh = own.welded_vertices() == rule.garment_vertices() &&
                        own.welded_faces.rows() == rule.garment_faces.rows() && own.welded_faces == rule.garment_faces;
  if (!own_mesh || !coarse_enough(coarse.welded_vertices(), own.welded_vertices()))
    return std::nullopt;
  return welded_upsampling_matrix(coarse, own);
}

learn::Rule upsample_rule(const learn::Rule& r, const Eigen::SparseMatrix<double>& U, const RowMatrixX3i& fine_faces) {
  if (U.cols() != r.garment_vertices()) throw InputError("upsample: the map does not fit the rule's garment");
  learn::Rule out = r;
  auto map = [&](const Eigen::VectorXd& x) {
    const RowMatrixX3d X = Eigen::Map<const RowMatrixX3d>(x.data(), x.size() / 3, 3);
    const RowMatrixX3d Y = U * X;
    return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(Y.data(), Y.size()));
  };
  out.garment_pca.mean = map(r.garment_pca.mean);
  out.garment_pca.basis.resize(3 * U.rows(), r.garment_pca.components());
  for (int k = 0; k < r.garment_pca.components(); ++k) out.garment_pca.basis.col(k) = map(r.garment_pca.basis.col(k));
  out.garment_faces = fine_faces;
  out.prepare();
  return out;
}

}  // namespace vfit::pipeline
