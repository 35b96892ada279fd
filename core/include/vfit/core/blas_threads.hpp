#pragma once
/// \file blas_threads.hpp
/// CHOLMOD's supernodal factorisation calls BLAS. vfit parallelises across independent jobs
/// (drapes, bodies) rather than inside one BLAS call, so it asks OpenBLAS for one thread per
/// call: results then do not depend on the core count, and concurrent calls from several threads
/// are safe with the pthread build of OpenBLAS (libopenblas0-pthread; the serial build is not
/// safe to call from two threads at once).

namespace vfit {

/// Sets the number of OpenBLAS threads if the loaded BLAS is OpenBLAS (looked up at run time);
/// returns false and does nothing for another BLAS.
bool set_blas_threads(int threads);

}  // namespace vfit

namespace vfit {

/// Debian's CHOLMOD (SuiteSparse 5.12) runs parts of its supernodal factorisation in OpenMP
/// regions with a compiled-in team of 4 threads, which on small systems cost more in wake-ups than
/// they save (measured: 2× slower factorisations of a 2,757-dof cloth system on 2 cores). Only
/// the OMP_THREAD_LIMIT environment variable caps such teams, and libgomp reads it when it is
/// loaded, before main(). So a program calls this first thing in main(): if OMP_THREAD_LIMIT is
/// unset, it sets it to 1 and re-executes itself (/proc/self/exe) with the same arguments; if the
/// variable is set (by the user, or by the re-execution) it returns at once. Returns normally if
/// re-execution is impossible.
void limit_openmp_threads(char** argv);

}  // namespace vfit
