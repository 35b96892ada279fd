#include "vfit/sim/sim_loop.hpp"

#include <chrono>

namespace vfit::sim {

RunStats run_to_rest(ClothStepper& sim, const RestRule& rule, const std::function<bool(const ClothStepper&)>& frame) {
  const auto t0 = std::chrono::steady_clock::now();
  const double start = sim.time();
  const int steps0 = sim.steps(), rb0 = sim.rollbacks();
  const SimTimers timers0 = sim.timers();
  double still_since = -1;
  RunStats s;
  while (sim.time() - start < rule.max_time) {
    sim.step();
    const double v = rule.moving_fraction > 0 ? sim.speed_quantile(1.0 - rule.moving_fraction) : sim.max_speed();
    if (v < rule.rest_speed) {
      if (still_since < 0) still_since = sim.time();
      if (sim.time() - still_since >= rule.rest_hold) {
        s.converged = true;
        break;
      }
    } else {
      still_since = -1;
    }
    if (frame && !frame(sim)) break;
  }
  s.steps = sim.steps() - steps0;
  s.rollbacks = sim.rollbacks() - rb0;
  s.simulated_time = sim.time() - start;
  s.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  s.max_speed = sim.max_speed();
  s.median_speed = sim.speed_quantile(0.5);
  s.p99_speed = sim.speed_quantile(0.99);
  s.timers.assembly = sim.timers().assembly - timers0.assembly;
  s.timers.factorization = sim.timers().factorization - timers0.factorization;
  s.timers.solve = sim.timers().solve - timers0.solve;
  s.timers.collision = sim.timers().collision - timers0.collision;
  return s;
}

nlohmann::json to_json(const RunStats& s) {
  return {{"converged", s.converged},
          {"steps", s.steps},
          {"rollbacks", s.rollbacks},
          {"simulated_time_s", s.simulated_time},
          {"wall_time_s", s.wall_time},
          {"final_max_speed_m_per_s", s.max_speed},
          {"final_median_speed_m_per_s", s.median_speed},
          {"final_p99_speed_m_per_s", s.p99_speed},
          {"time_split_s",
           {{"assembly", s.timers.assembly},
            {"factorization", s.timers.factorization},
            {"solve", s.timers.solve},
            {"collision", s.timers.collision}}}};
}

}  // namespace vfit::sim
