// What the step loop calls at output times; observers decide what is written (the loop does not).
#pragma once

namespace sheetflow {

class Simulation;

class Observer {
 public:
  virtual ~Observer() = default;
  virtual void observe(const Simulation& sim) = 0;
  virtual void finish(const Simulation& sim) { observe(sim); }
};

}  // namespace sheetflow
