#pragma once
/// \file openmp_regions.hpp
/// CHOLMOD's OpenMP regions, run in the calling thread.
///
/// Debian's CHOLMOD (SuiteSparse 5.12) is built with OpenMP: its supernodal factorisation opens a
/// `#pragma omp parallel for` region, with a compiled-in team of 4, for each large enough step of
/// each supernode (clearing it, building its row map, copying A's columns into it). vfit runs one
/// solver per thread (parallel drapes, bodies, sizes), so those teams only compete with it: teams
/// of 4 made small factorisations 2× slower on 2 cores, and even a team of one (libgomp capped by
/// `OMP_THREAD_LIMIT=1`, as vfit used to set) costs libgomp a team set-up and a futex wake per
/// region — some 2,000 system calls per factorisation of a 5 cm garment's 2,538-unknown system.
///
/// vfit_linalg therefore defines `GOMP_parallel`, the libgomp entry point that GCC compiles
/// `#pragma omp parallel` to and the only one libcholmod imports (besides omp_get_num_threads and
/// omp_get_thread_num). The program's definition is the one libcholmod binds to (the dynamic
/// linker searches the program before the libraries it loads; the link option
/// `--undefined=GOMP_parallel` that vfit::linalg carries makes every program that links it contain
/// the definition). Outside any OpenMP region it runs the region's body once, in the calling
/// thread, where omp_get_num_threads() is 1 and omp_get_thread_num() 0: the whole loop, what a
/// team of one computes, with the same arithmetic, so results are bit for bit those of
/// `OMP_THREAD_LIMIT=1`. Inside an active OpenMP region (a caller's own), when the user asks for
/// teams with `OMP_THREAD_LIMIT` above 1, or with `VFIT_OPENMP_REGIONS=libgomp` (for comparisons:
/// with `OMP_THREAD_LIMIT=1` too, libgomp's one-thread teams), it hands the region to libgomp's
/// own `GOMP_parallel`.
namespace vfit::linalg {

/// Whether OpenMP regions opened outside any other run in the calling thread: false when the
/// environment sets `OMP_THREAD_LIMIT` above 1 (libgomp's teams then, up to that many threads)
/// or `VFIT_OPENMP_REGIONS=libgomp`.
bool openmp_regions_inline();

/// OpenMP regions run in the calling thread so far, over the process (0 until CHOLMOD or another
/// library opens one; a program where libgomp's definition bound first would count none).
long inline_openmp_regions();

}  // namespace vfit::linalg
