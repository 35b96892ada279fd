#pragma once
// `--frames DIR` of vfit sim and vfit drape: the cloth every 0.1 s of simulated time as
// DIR/frame_NNNN.ply.
#include "vfit/core/mesh_io.hpp"
#include "vfit/sim/cloth_stepper.hpp"

#include <cstdio>
#include <string>

namespace vfit::app {

class FrameWriter {
public:
  explicit FrameWriter(std::string dir, double every = 0.1) : m_dir(std::move(dir)), m_every(every) {}
  /// Writes a frame if one is due; does nothing without a folder.
  void operator()(const sim::ClothStepper& s) {
    if (m_dir.empty() || s.time() < m_next) return;
    char name[64];
    std::snprintf(name, sizeof name, "/frame_%04d.ply", m_count++);
    write_mesh(m_dir + name, TriMesh{s.positions(), s.model().faces});
    m_next += m_every;
  }

private:
  std::string m_dir;
  double m_every, m_next = 0;
  int m_count = 0;
};

}  // namespace vfit::app
