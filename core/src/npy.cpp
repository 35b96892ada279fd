#include "vfit/core/npy.hpp"

#include "vfit/core/atomic_file.hpp"
#include "vfit/core/error.hpp"

#include <xtensor/xadapt.hpp>
#include <xtensor/xnpy.hpp>

#include <fstream>
#include <numeric>

namespace vfit {

namespace {
template <typename T>
void write_any(const std::filesystem::path& file, const T* data, const std::vector<std::size_t>& shape) {
  const std::size_t n = std::accumulate(shape.begin(), shape.end(), std::size_t{1}, std::multiplies<>());
  auto view = xt::adapt(data, n, xt::no_ownership(), shape);
  atomic_write(file, [&](const std::filesystem::path& tmp) {
    try {
      xt::dump_npy(tmp.string(), view);
    } catch (const std::exception& e) {
      throw IoError(tmp, e.what());
    }
  });
}

template <typename T>
NpyArray<T> read_any(const std::filesystem::path& file, const char* dtype) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, "cannot open the .npy file");
  // Check the header ourselves first: xtensor's loader is terse about what is wrong.
  char magic[6] = {};
  in.read(magic, 6);
  if (!in || std::string(magic, 6) != "\x93NUMPY") throw InputError(file, "not an .npy file (bad magic)");
  in.seekg(0);
  try {
    auto f = xt::detail::load_npy_file(in);
    if (!in) throw InputError(file, "truncated: the data are shorter than the header's shape");
    if (f.m_fortran_order) throw InputError(file, "in Fortran order; vfit reads C-order arrays");
    auto a = std::move(f).cast<T, xt::layout_type::row_major>();
    NpyArray<T> out;
    out.shape.assign(a.shape().begin(), a.shape().end());
    out.data.assign(a.begin(), a.end());
    return out;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(file, std::string("cannot read as a C-order ") + dtype + " array: " + e.what());
  }
}
}  // namespace

void write_npy(const std::filesystem::path& file, const double* data, const std::vector<std::size_t>& shape) {
  write_any(file, data, shape);
}
void write_npy(const std::filesystem::path& file, const int* data, const std::vector<std::size_t>& shape) {
  write_any(file, data, shape);
}
NpyArray<double> read_npy_f64(const std::filesystem::path& file) { return read_any<double>(file, "float64"); }
NpyArray<int> read_npy_i32(const std::filesystem::path& file) { return read_any<int>(file, "int32"); }

}  // namespace vfit
