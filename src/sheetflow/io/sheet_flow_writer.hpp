// The files of a sheet-flow run (flux.csv, cycles.csv, profiles.csv), written row by row as GrowingFiles,
// and its summary.json.
#pragma once

#include <string>
#include <vector>

#include "sheetflow/io/growing_file.hpp"
#include "sheetflow/protocols/sheet_flow.hpp"

namespace sheetflow {

class SheetFlowWriter : public SheetFlowSink {
 public:
  explicit SheetFlowWriter(const std::string& run_dir);
  // Continues the files of an interrupted run, cut back to the sizes saved with its checkpoint.
  SheetFlowWriter(const std::string& run_dir, const std::string& saved_sizes);
  std::string sizes();  // the files' sizes now, for a checkpoint
  void flux(const Simulation& sim, const FluxSample& f) override;
  void profile(const Simulation& sim, std::size_t period, double phase_in_period) override;
  void cycle(const CycleRecord& c) override;
  void finish();  // renames the files into place

 private:
  SheetFlowWriter(const std::string& run_dir, class BinaryIn in);
  GrowingFile flux_, cycles_, profiles_;
};

struct SheetFlowSummary {
  std::string title, shape;
  double bed_slope = 0.0, period_s = 0.0, amplitude_m_per_s = 0.0;
  std::size_t mobile_bodies = 0, fixed_bodies = 0;
  double dt_s = 0.0, wall_seconds = 0.0;
  std::uint64_t steps = 0;
};

// Mean and sample standard deviation of Q over the scored first half cycles, second half cycles and
// periods, the peak rates, and the settings, as JSON.
std::string sheet_flow_summary_json(const SheetFlowSummary& s, const std::vector<CycleRecord>& cycles);

}  // namespace sheetflow
