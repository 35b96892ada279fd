#pragma once
/// \file timer.hpp
/// Wall time of a stage, in seconds, from a steady-clock start: the one timer of vfit's figures.
#include <chrono>

namespace vfit {

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace vfit
