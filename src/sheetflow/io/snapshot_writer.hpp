// Particle snapshots: one HDF5 file per run (snapshots.h5) holding, per saved frame, every body's position,
// orientation, velocity and angular velocity, every ball's position and velocity, and the fluid profiles;
// sizes, shapes, units and the resolved case once. docs/OUTPUTS.md lists every dataset.
//
// The file grows as `snapshots.h5.partial`, written in HDF5's single-writer/multiple-reader mode, so that it
// stays readable (h5py: File(..., swmr=True)) while the run goes on and after a kill. finish() renames it to
// snapshots.h5 and writes snapshots.xdmf beside it, which ParaView opens as a time series of balls.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sheetflow/engine/observer.hpp"

namespace sheetflow {

struct SnapshotFileInfo {
  std::string title;       // the case's title
  std::string case_toml;   // the resolved case, stored as an attribute
};

class SnapshotWriter final : public Observer {
 public:
  // Where a checkpointed run stood: frames written and the time the next one is due.
  struct Resume {
    std::uint64_t frames = 0;
    double next_time_s = 0.0;
  };
  // Starts `<path>.partial` (path: .../snapshots.h5) for this simulation's bodies, balls and fluid. A frame is
  // written at the first observed time at or after every multiple of interval_s (> 0).
  SnapshotWriter(std::string path, const Simulation& sim, const SnapshotFileInfo& info, double interval_s);
  // Continues an interrupted run: a new `<path>.partial` holding the first `resume.frames` frames of the old
  // one (later frames, written after the checkpoint, are dropped: the run writes them again). Throws
  // std::runtime_error naming the file if it is missing, damaged or has fewer frames.
  SnapshotWriter(std::string path, const Simulation& sim, const SnapshotFileInfo& info, double interval_s,
                 const Resume& resume);
  ~SnapshotWriter() override;  // an unfinished file stays `.partial` (readable)

  void observe(const Simulation& sim) override;  // writes a frame if one is due
  void finish(const Simulation& sim) override;   // a last frame (unless just written), rename, XDMF
  // To disk, before a checkpoint records resume_state(); also writes snapshots.xdmf for the frames so far
  // (pointing at the .partial), so that an unfinished run can be opened in ParaView.
  void flush();
  Resume resume_state() const { return {frames_, next_time_s_}; }
  std::uint64_t frames() const { return frames_; }
  const std::string& path() const { return path_; }

 struct File;  // the open HDF5 file (defined in the .cpp)

 private:
  void write(const Simulation& sim);
  std::string path_;
  double interval_s_;
  double next_time_s_ = 0.0;
  std::uint64_t frames_ = 0, last_step_ = ~std::uint64_t{0};
  std::vector<double> times_;  // of the frames written, s
  std::unique_ptr<File> file_;
};

// Writes `xdmf_path` (atomically) describing the snapshot file `h5_path` (in the same folder) for ParaView: a
// temporal collection of point sets, one point per ball, with radius, velocity, body, shape and fixed as fields;
// `xdmf_path` for ParaView's legacy XDMF Reader, and the same name with `.xmf` for its default Xdmf3 readers.
void write_snapshot_xdmf(const std::string& h5_path, const std::string& xdmf_path, const std::vector<double>& times_s,
                         std::size_t balls);

}  // namespace sheetflow
