#pragma once
/// \file progress.hpp
/// A thread-safe text progress bar with rate and ETA, drawn on stderr when it is a terminal (and
/// as occasional plain lines otherwise, so logs stay readable).
#include <chrono>
#include <mutex>
#include <string>

namespace vfit {

class ProgressBar {
public:
  /// `total` units of work, labelled `label`. `enabled = false` silences it (tests, --quiet).
  ProgressBar(std::string label, long total, bool enabled = true);
  ~ProgressBar();
  /// Adds `n` finished units and redraws (throttled to ~10 Hz).
  void advance(long n = 1, const std::string& status = {});
  /// Draws the final state and ends the line.
  void finish();

private:
  void draw(bool final);
  std::string m_label;
  long m_total;
  long m_done = 0;
  bool m_enabled;
  bool m_tty;
  bool m_finished = false;
  std::string m_status;
  std::chrono::steady_clock::time_point m_start, m_last_draw;
  std::mutex m_mutex;
};

}  // namespace vfit
