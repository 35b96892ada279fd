#include "vfit/learn/rule.hpp"

#include "vfit/core/atomic_file.hpp"
#include "vfit/core/error.hpp"
#include "vfit/core/json_fields.hpp"
#include "vfit/core/hash.hpp"

#include <cstring>

namespace vfit::learn {
namespace fs = std::filesystem;

namespace {

constexpr char kMagic[8] = {'V', 'F', 'I', 'T', 'R', 'U', 'L', 'E'};
constexpr std::uint32_t kVersion = 3;  // 3: the garment rest shape after the faces; 2: the skip-layer weights after b2


class Writer {
public:
  template <typename T>
  void pod(const T& v) {
    const char* p = reinterpret_cast<const char*>(&v);
    buf.insert(buf.end(), p, p + sizeof(T));
  }
  void str(const std::string& s) {
    pod<std::uint64_t>(s.size());
    buf.insert(buf.end(), s.begin(), s.end());
  }
  template <typename M>
  void mat(const M& m) {
    pod<std::uint64_t>(m.rows());
    pod<std::uint64_t>(m.cols());
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      for (Eigen::Index i = 0; i < m.rows(); ++i) pod(m(i, j));
  }
  std::string buf;
};

class Reader {
public:
  Reader(const fs::path& f, std::string data) : file(f), buf(std::move(data)) {}
  void need(size_t n) {
    if (pos > end || n > end - pos) throw InputError(file, "truncated rule file");  // no overflow for huge n
  }
  template <typename T>
  T pod() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, buf.data() + pos, sizeof(T));
    pos += sizeof(T);
    return v;
  }
  std::string str() {
    const auto n = pod<std::uint64_t>();
    need(n);
    std::string s = buf.substr(pos, n);
    pos += n;
    return s;
  }
  template <typename Scalar>
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> mat() {
    const auto r = pod<std::uint64_t>(), c = pod<std::uint64_t>();
    if (r > (1ull << 31) || c > (1ull << 31)) throw InputError(file, "corrupted rule file (absurd array size)");
    // r·c·sizeof may overflow 64 bits: compare by division with what the file still holds.
    if (c != 0 && r > (end - pos) / sizeof(Scalar) / c) throw InputError(file, "truncated rule file (an array larger than the file)");
    need(r * c * sizeof(Scalar));
    Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> m(r, c);
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      for (Eigen::Index i = 0; i < m.rows(); ++i) m(i, j) = pod<Scalar>();
    return m;
  }
  /// A column vector (an n×1 array; n×0 reads as empty): assigning another shape to a vector
  /// would be undefined.
  Eigen::VectorXd vec() {
    const Eigen::MatrixXd m = mat<double>();
    if (m.cols() > 1)
      throw InputError(file, "corrupted rule file (a vector stored as a " + std::to_string(m.rows()) + "×" +
                                 std::to_string(m.cols()) + " array)");
    return m.cols() == 1 ? Eigen::VectorXd(m.col(0)) : Eigen::VectorXd();
  }
  fs::path file;
  std::string buf;
  size_t pos = 0, end = 0;
};

void write_pca(Writer& w, const Pca& p) {
  w.mat(p.mean);
  w.mat(p.basis);
  w.mat(p.variance);
  w.pod(p.total_variance);
}

Pca read_pca(Reader& r) {
  Pca p;
  p.mean = r.vec();
  p.basis = r.mat<double>();
  p.variance = r.vec();
  p.total_variance = r.pod<double>();
  return p;
}

}  // namespace

void Rule::validate(const std::string& what) const {
  auto fail = [&](const std::string& m) { throw InputError(what + ": inconsistent rule (" + m + ")"); };
  if (body_pca.basis.rows() != body_pca.mean.size() || garment_pca.basis.rows() != garment_pca.mean.size())
    fail("PCA basis and mean differ in size");
  if (body_pca.dimension() % 3 || garment_pca.dimension() % 3) fail("PCA dimension is not a multiple of 3");
  if (net.inputs() != body_pca.components() || net.outputs() != garment_pca.components())
    fail("network is " + std::to_string(net.inputs()) + " → " + std::to_string(net.outputs()) + ", PCAs are " +
         std::to_string(body_pca.components()) + " → " + std::to_string(garment_pca.components()));
  if (body_scale.mean.size() != net.inputs() || garment_scale.mean.size() != net.outputs()) fail("standardisation size");
  if (body_scale.scale.size() != body_scale.mean.size() || garment_scale.scale.size() != garment_scale.mean.size())
    fail("standardisation scale size");
  if ((body_scale.scale.array() <= 0).any() || (garment_scale.scale.array() <= 0).any()) fail("a standardisation scale is not positive");
  if (body_pca.variance.size() != body_pca.components() || garment_pca.variance.size() != garment_pca.components())
    fail("PCA variance size");
  if (net.b1.size() != net.hidden() || net.W2.cols() != net.hidden() || net.b2.size() != net.outputs()) fail("network layer sizes");
  for (const Eigen::MatrixXd* m : {&body_pca.basis, &garment_pca.basis, &net.W1, &net.W2, &net.W0})
    if (!m->allFinite()) fail("non-finite weights");
  for (const Eigen::VectorXd* v : {&body_pca.mean, &garment_pca.mean, &body_scale.mean, &body_scale.scale, &garment_scale.mean,
                                   &garment_scale.scale, &net.b1, &net.b2})
    if (!v->allFinite()) fail("non-finite values");
  if (net.W0.size() && (net.W0.rows() != net.outputs() || net.W0.cols() != net.inputs())) fail("skip-layer weights size");
  if (garment_faces.size() > 0 && (garment_faces.maxCoeff() >= garment_vertices() || garment_faces.minCoeff() < 0))
    fail("garment face index out of range 0.." + std::to_string(garment_vertices() - 1));
  if (!garment_rest.empty()) garment_rest.validate(static_cast<int>(garment_faces.rows()), garment_vertices(), what);
}

void Rule::prepare() {
  auto f = std::make_shared<Fast>();
  f->body_basis = body_pca.basis.cast<float>();
  f->garment_basis = garment_pca.basis.cast<float>();
  fast = std::move(f);
}

RowMatrixX3d Rule::predict(const RowMatrixX3d& body) const {
  if (body.rows() != body_vertices())
    throw InputError("the body has " + std::to_string(body.rows()) + " vertices; the rule " + garment + "-" + size +
                     " expects " + std::to_string(body_vertices()));
  check_finite(body, "body positions");
  if (fast && fast->body_basis.rows() == body.size() && fast->garment_basis.rows() == garment_pca.dimension()) {
    // Centred in double before the single-precision products, and the garment mean added in
    // double after them: the floats then carry only the (centimetre-scale) deviations, and the
    // result is within about 1e-7 m of the double-precision path.
    const Eigen::Map<const Eigen::VectorXd> x(body.data(), body.size());
    const Eigen::VectorXf xc = (x - body_pca.mean).cast<float>();
    const Eigen::RowVectorXd c = (fast->body_basis.transpose() * xc).cast<double>().transpose();
    const Eigen::VectorXf g = garment_scale.invert(net.evaluate(body_scale.apply(c))).row(0).transpose().cast<float>();
    RowMatrixX3d out(garment_vertices(), 3);
    Eigen::Map<Eigen::VectorXd>(out.data(), out.size()) = garment_pca.mean + (fast->garment_basis * g).cast<double>();
    return out;
  }
  const Eigen::Map<const Eigen::VectorXd> x(body.data(), body.size());
  const Eigen::RowVectorXd c = body_pca.project(x).transpose();
  const Eigen::RowVectorXd g = garment_scale.invert(net.evaluate(body_scale.apply(c)));
  const Eigen::VectorXd y = garment_pca.reconstruct(g.transpose());
  return Eigen::Map<const RowMatrixX3d>(y.data(), garment_vertices(), 3);
}

void write_rule(const fs::path& file, const Rule& r) {
  r.validate(file.string());
  Writer w;
  w.buf.append(kMagic, 8);
  w.pod(kVersion);
  w.str(r.garment);
  w.str(r.size);
  write_pca(w, r.body_pca);
  write_pca(w, r.garment_pca);
  for (const Standardizer* s : {&r.body_scale, &r.garment_scale}) {
    w.mat(s->mean);
    w.mat(s->scale);
  }
  w.mat(r.net.W1);
  w.mat(r.net.b1);
  w.mat(r.net.W2);
  w.mat(r.net.b2);
  w.mat(r.net.W0);
  w.mat(Eigen::MatrixXi(r.garment_faces));
  const GarmentRest& g = r.garment_rest;
  w.str(nlohmann::json{{"fabric", g.fabric}, {"stretch_warp_N_per_m", g.stretch_warp}, {"stretch_weft_N_per_m", g.stretch_weft},
                       {"shear_N_per_m", g.shear}, {"stretch_limit", g.stretch_limit}, {"pattern_hash", g.pattern_hash},
                       {"size_chart_cm", g.size_chart}}
            .dump());
  w.mat(Eigen::MatrixXd(g.rest));
  w.mat(Eigen::MatrixXi(g.feature));
  w.pod(fnv1a64(w.buf.data(), w.buf.size()));
  write_bytes_atomic(file, w.buf.data(), w.buf.size());
}

Rule read_rule(const fs::path& file) {
  if (!fs::exists(file)) throw InputError(file, "no such rule file");
  Reader r(file, read_text(file));
  if (r.buf.size() < 8 + 4 + 8 || std::memcmp(r.buf.data(), kMagic, 8) != 0) throw InputError(file, "not a vfit rule file");
  r.end = r.buf.size() - 8;
  std::uint64_t stored;
  std::memcpy(&stored, r.buf.data() + r.end, 8);
  r.pos = 8;
  const auto version = r.pod<std::uint32_t>();
  if (version < 1 || version > kVersion)
    throw InputError(file, "rule file version " + std::to_string(version) + " (this vfit reads 1 to 3)");
  if (stored != fnv1a64(r.buf.data(), r.end)) throw InputError(file, "corrupted rule file (checksum mismatch)");
  Rule rule;
  rule.garment = r.str();
  rule.size = r.str();
  rule.body_pca = read_pca(r);
  rule.garment_pca = read_pca(r);
  for (Standardizer* s : {&rule.body_scale, &rule.garment_scale}) {
    s->mean = r.vec();
    s->scale = r.vec();
  }
  rule.net.W1 = r.mat<double>();
  rule.net.b1 = r.vec();
  rule.net.W2 = r.mat<double>();
  rule.net.b2 = r.vec();
  if (version >= 2) rule.net.W0 = r.mat<double>();
  {
    const Eigen::MatrixXi faces = r.mat<int>();
    if (faces.size() && faces.cols() != 3) throw InputError(file, "corrupted rule file (faces are not #F×3)");
    rule.garment_faces = faces.size() ? RowMatrixX3i(faces) : RowMatrixX3i();
  }
  if (version >= 3) {
    GarmentRest& g = rule.garment_rest;
    nlohmann::json meta;
    try {
      meta = nlohmann::json::parse(r.str());
    } catch (const nlohmann::json::exception&) {
      throw InputError(file, "corrupted rule file (the garment metadata is not JSON)");
    }
    const JsonFields m(meta, file, "garment_rest");
    // A rule trained without its garment's rest shape stores empty names and zeros here.
    g.fabric = m.at("fabric").string(128, true);
    g.stretch_warp = m.at("stretch_warp_N_per_m").number(0, 1e9, "N/m");
    g.stretch_weft = m.at("stretch_weft_N_per_m").number(0, 1e9, "N/m");
    g.shear = m.at("shear_N_per_m").number(0, 1e9, "N/m");
    g.stretch_limit = m.at("stretch_limit").number(0, 100);
    g.pattern_hash = m.at("pattern_hash").string(64, true);
    const JsonFields chart = m.at("size_chart_cm");
    if (!chart.json().is_null())  // null: no size-chart row
      for (const std::string& k : chart.keys(32)) chart.at(k).number(0, 1000, "cm");
    g.size_chart = chart.json();
    const Eigen::MatrixXd rest = r.mat<double>();
    const Eigen::MatrixXi feature = r.mat<int>();
    if (rest.size() && rest.cols() != 4) throw InputError(file, "corrupted rule file (rest shape is not #F×4)");
    if (feature.size() && feature.cols() != 1) throw InputError(file, "corrupted rule file (vertex features are not #V×1)");
    g.rest = rest;
    g.feature = feature.size() ? Eigen::VectorXi(feature.col(0)) : Eigen::VectorXi();
  }
  if (r.pos != r.end) throw InputError(file, "corrupted rule file (trailing bytes)");
  rule.validate(file.string());
  rule.prepare();
  return rule;
}

}  // namespace vfit::learn
