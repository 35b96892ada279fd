#include "vfit/linalg/openmp_regions.hpp"

#include <dlfcn.h>

#include <atomic>
#include <cstdlib>
#include <cstring>

namespace {

using RegionBody = void (*)(void*);
using GompParallel = void (*)(RegionBody, void*, unsigned, unsigned);
using OmpGetLevel = int (*)();

std::atomic<long> g_inline_regions{0};

/// libgomp's functions, looked up after this object (RTLD_NEXT: also from a Python module, whose
/// libraries are not in the global scope); null where libgomp is not loaded.
GompParallel libgomp_parallel() {
  static const auto f = reinterpret_cast<GompParallel>(dlsym(RTLD_NEXT, "GOMP_parallel"));
  return f;
}
OmpGetLevel libgomp_level() {
  static const auto f = reinterpret_cast<OmpGetLevel>(dlsym(RTLD_NEXT, "omp_get_level"));
  return f;
}

bool teams_requested() {
  const char* limit = std::getenv("OMP_THREAD_LIMIT");
  const char* regions = std::getenv("VFIT_OPENMP_REGIONS");
  return (limit && std::atol(limit) > 1) || (regions && std::strcmp(regions, "libgomp") == 0);
}

}  // namespace

namespace vfit::linalg {

bool openmp_regions_inline() {
  static const bool inline_regions = !teams_requested();
  return inline_regions;
}

long inline_openmp_regions() { return g_inline_regions.load(std::memory_order_relaxed); }

}  // namespace vfit::linalg

/// libgomp's entry point for `#pragma omp parallel` (see openmp_regions.hpp): `fn(data)` is the
/// region's body, run here by the calling thread alone unless a region is already active or
/// teams were asked for.
extern "C" __attribute__((visibility("default"))) void GOMP_parallel(RegionBody fn, void* data, unsigned num_threads,
                                                                     unsigned flags) {
  const OmpGetLevel level = libgomp_level();
  const GompParallel parallel = libgomp_parallel();
  if (!parallel || (vfit::linalg::openmp_regions_inline() && (!level || level() == 0))) {
    g_inline_regions.fetch_add(1, std::memory_order_relaxed);
    fn(data);
    return;
  }
  parallel(fn, data, num_threads, flags);
}
