// timeseries.csv of a run: energies, contacts, largest overlap; one row per output, appended (GrowingFile).
#pragma once

#include <string>

#include "sheetflow/engine/observer.hpp"
#include "sheetflow/io/growing_file.hpp"

namespace sheetflow {

class TimeSeriesWriter : public Observer {
 public:
  explicit TimeSeriesWriter(std::string path);
  void observe(const Simulation& sim) override;
  void finish(const Simulation& sim) override;
  static const char* header();

 private:
  GrowingFile file_;
  std::uint64_t last_step_ = ~std::uint64_t{0};
};

}  // namespace sheetflow
