#include "vfit/pipeline/upsample.hpp"

#include "vfit/core/error.hpp"


namespace vfit::pipeline {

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
