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
