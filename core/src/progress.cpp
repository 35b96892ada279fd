#include "vfit/core/progress.hpp"

#include <cstdio>
#include <unistd.h>

namespace vfit {

ProgressBar::ProgressBar(std::string label, long total, bool enabled)
    : m_label(std::move(label)), m_total(total), m_enabled(enabled), m_tty(::isatty(2) != 0),
      m_start(std::chrono::steady_clock::now()), m_last_draw(m_start) {}

ProgressBar::~ProgressBar() {
  if (!m_finished) finish();
}

void ProgressBar::advance(long n, const std::string& status) {
  std::lock_guard lock(m_mutex);
  m_done += n;
  if (!status.empty()) m_status = status;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - m_last_draw).count();
  if (since > (m_tty ? 0.1 : 10.0) && m_done < m_total) {
    m_last_draw = now;
    draw(false);
  }
}

void ProgressBar::finish() {
  std::lock_guard lock(m_mutex);
  if (m_finished) return;
  m_finished = true;
  draw(true);
}

void ProgressBar::draw(bool final) {
  if (!m_enabled) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
  const double frac = m_total > 0 ? double(m_done) / double(m_total) : 1.0;
  const double eta = m_done > 0 ? elapsed * (double(m_total - m_done) / double(m_done)) : 0.0;
  constexpr int width = 30;
  const int filled = static_cast<int>(frac * width + 0.5);
  std::string bar(filled, '#');
  bar.resize(width, '-');
  char line[512];
  std::snprintf(line, sizeof line, "%s [%s] %ld/%ld %3.0f%%  %.1fs elapsed, ETA %.1fs %s", m_label.c_str(),
                bar.c_str(), m_done, m_total, 100.0 * frac, elapsed, eta, m_status.c_str());
  if (m_tty)
    std::fprintf(stderr, "\r%s\033[K%s", line, final ? "\n" : "");
  else
    std::fprintf(stderr, "%s\n", line);
  std::fflush(stderr);
}

}  // namespace vfit
