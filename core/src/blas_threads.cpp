#include "vfit/core/blas_threads.hpp"

#include <dlfcn.h>

namespace vfit {

bool set_blas_threads(int threads) {
  using SetThreads = void (*)(int);
  auto* f = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  if (!f) return false;
  f(threads);
  return true;
}

}  // namespace vfit

#include <cstdlib>
#include <unistd.h>

namespace vfit {

void limit_openmp_threads(char** argv) {
  if (std::getenv("OMP_THREAD_LIMIT")) return;
  if (setenv("OMP_THREAD_LIMIT", "1", 1) != 0) return;
  execv("/proc/self/exe", argv);  // returns only on failure; then carry on as we are
}

}  // namespace vfit
