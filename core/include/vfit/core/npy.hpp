#pragma once
/// \file npy.hpp
/// NumPy `.npy` arrays (format 1.0, little-endian, C order), read and written through xtensor's
/// `xnpy.hpp`, so datasets open with `numpy.load` and no custom code. Writes are atomic.
#include <filesystem>
#include <vector>

#include <Eigen/Core>

namespace vfit {

/// A dense array read from an .npy file: shape and data in C (row-major) order.
template <typename T>
struct NpyArray {
  std::vector<std::size_t> shape;
  std::vector<T> data;
};

/// Writes `data` (C order) with `shape` as float64 / int32. Throws IoError on failure.
void write_npy(const std::filesystem::path& file, const double* data, const std::vector<std::size_t>& shape);
void write_npy(const std::filesystem::path& file, const int* data, const std::vector<std::size_t>& shape);

/// Reads a float64 (`<f8`) or int32 (`<i4`) array. Throws InputError naming the file when it is
/// missing, not an .npy file, of another dtype, in Fortran order or truncated.
NpyArray<double> read_npy_f64(const std::filesystem::path& file);
NpyArray<int> read_npy_i32(const std::filesystem::path& file);

}  // namespace vfit
