#pragma once
/// \file sim_loop.hpp
/// Running a simulator to rest: the stop rule and the statistics written beside every result.
#include "vfit/sim/cloth_sim.hpp"

#include <nlohmann/json.hpp>

#include <functional>
#include <string>

namespace vfit::sim {

/// Static when the largest vertex speed stays below `rest_speed` for `rest_hold` seconds;
/// otherwise the run stops at `max_time` and reports "not converged".
struct RestRule {
  double rest_speed = 0.001;  ///< m/s
  double rest_hold = 0.2;     ///< s
  double max_time = 5.0;      ///< s of simulated time
};

struct RunStats {
  bool converged = false;
  int steps = 0, rollbacks = 0;
  double simulated_time = 0, wall_time = 0;  ///< s
  double max_speed = 0;                       ///< m/s at the end
  SimTimers timers;
};

/// Steps until the rest rule holds or max_time passes. `frame(sim)` is called after every step
/// (progress bars, frame dumps); returning false stops the run early.
RunStats run_to_rest(ClothSimulator& sim, const RestRule& rule,
                     const std::function<bool(const ClothSimulator&)>& frame = {});

nlohmann::json to_json(const RunStats& s);

}  // namespace vfit::sim
