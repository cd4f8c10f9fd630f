// The MPI job a sweep runs in. Started by mpirun (or srun with an MPI plugin) the sweep's processes are the
// ranks of one job: rank 0 hands out the cases, the others ask it for them. Started on its own, a sweep is one
// rank and never initialises MPI: no singleton helper process, and nothing of OpenMPI in a plain run.
#pragma once

#include <cstdint>
#include <string>

namespace sheetflow::app {

// A sweep process to rank 0: the case that ended in one of its worker slots (-1: none yet), how it ended
// (a CaseState), its wall time, and whether the slot wants another case.
struct SlotReport {
  std::int64_t case_index = -1;
  std::int64_t state = 0;
  std::int64_t wall_ms = 0;
  std::int64_t wants_more = 1;
};

class Ranks {
 public:
  // Initialises MPI when an MPI launcher started this process. Throws std::runtime_error when srun started
  // several tasks that cannot form one MPI job (each would run the whole sweep).
  Ranks();
  ~Ranks();
  Ranks(const Ranks&) = delete;
  Ranks& operator=(const Ranks&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool mpi() const { return mpi_; }

  // Rank 0's `text` on every rank.
  std::string broadcast(const std::string& text) const;
  // Ranks > 0: sends `r` to rank 0 and, when it wants more, waits for the answer: a case index, or -1 (no more).
  std::int64_t report(const SlotReport& r) const;
  // Rank 0: a report from another rank if one is waiting (does not block).
  bool poll(SlotReport& r, int& from) const;
  // Rank 0: the answer to a report that wanted more.
  void assign(int to, std::int64_t case_index) const;
  // Ends every rank of the job (after an error that would leave the others waiting for ever).
  [[noreturn]] void abort(int code) const;

 private:
  bool mpi_ = false;
  int rank_ = 0, size_ = 1;
};

// This machine's name, for the status files and messages.
std::string host_name();

}  // namespace sheetflow::app
