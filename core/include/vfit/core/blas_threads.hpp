#pragma once
/// \file blas_threads.hpp
/// CHOLMOD's supernodal factorisation calls BLAS. vfit parallelises across independent jobs
/// (drapes, bodies) rather than inside one BLAS call, so it asks OpenBLAS for one thread per
/// call: results then do not depend on the core count, and concurrent calls from several threads
/// are safe with the pthread build of OpenBLAS (libopenblas0-pthread; the serial build is not
/// safe to call from two threads at once). CHOLMOD's OpenMP regions are run in the calling thread
/// by vfit::linalg (linalg/openmp_regions.hpp).

namespace vfit {

/// Sets the number of OpenBLAS threads if the loaded BLAS is OpenBLAS (looked up at run time);
/// returns false and does nothing for another BLAS.
bool set_blas_threads(int threads);

}  // namespace vfit
