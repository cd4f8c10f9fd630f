// timeseries.csv of a run: energies, contacts, largest overlap; one row per output, appended (GrowingFile).
#pragma once

#include <string>

#include "sheetflow/engine/observer.hpp"
#include "sheetflow/io/growing_file.hpp"

namespace sheetflow {

class TimeSeriesWriter : public Observer {
 public:
  explicit TimeSeriesWriter(std::string path);
  // Continues the file of an interrupted run, cut back to the size saved with its checkpoint.
  TimeSeriesWriter(std::string path, std::uint64_t saved_size);
  std::uint64_t size() { return file_.size(); }  // bytes so far, for a checkpoint
  void observe(const Simulation& sim) override;
  void finish(const Simulation& sim) override;
  static const char* header();

 private:
  GrowingFile file_;
  std::uint64_t last_step_ = ~std::uint64_t{0};
};

}  // namespace sheetflow
