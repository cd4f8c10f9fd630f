// timeseries.csv of a dry run: energies, contacts, largest overlap; the file is valid after every write.
#pragma once

#include <string>

#include "sheetflow/engine/observer.hpp"

namespace sheetflow {

class TimeSeriesWriter : public Observer {
 public:
  explicit TimeSeriesWriter(std::string path);
  void observe(const Simulation& sim) override;
  void finish(const Simulation& sim) override;
  static const char* header();

 private:
  void flush();

  std::string path_, rows_;
  std::uint64_t last_step_ = ~std::uint64_t{0};
};

}  // namespace sheetflow
