// MPI for the sweep: launcher detection, and the few point-to-point messages of its schedule.
#include "sheetflow/app/mpi_ranks.hpp"

#include <mpi.h>
#include <unistd.h>

#include <cstdlib>
#include <stdexcept>
#include <vector>

namespace sheetflow::app {

namespace {

constexpr int kReportTag = 1, kAssignTag = 2;

// Set by mpirun (OpenMPI), by PMIx launchers (srun --mpi=pmix, prterun) and by PMI-1/2 ones (srun --mpi=pmi2,
// MPICH's hydra).
bool started_by_mpi_launcher() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

}  // namespace

Ranks::Ranks() {
  if (!started_by_mpi_launcher()) {
    const char* tasks = std::getenv("SLURM_STEP_NUM_TASKS");
    if (tasks && std::atoi(tasks) > 1)
      throw std::runtime_error(
          std::string("srun started ") + tasks +
          " tasks without an MPI plugin: each would run the whole sweep. Start the ranks with `srun --mpi=pmix` (see "
          "`srun --mpi=list`) or with `mpirun` inside the allocation (README, Sweeps)");
    return;
  }
  MPI_Init(nullptr, nullptr);
  mpi_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

Ranks::~Ranks() {
  if (mpi_) MPI_Finalize();
}

std::string Ranks::broadcast(const std::string& text) const {
  if (!mpi_) return text;
  long long n = static_cast<long long>(text.size());
  MPI_Bcast(&n, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  std::string out = rank_ == 0 ? text : std::string(static_cast<std::size_t>(n), '\0');
  MPI_Bcast(out.data(), static_cast<int>(n), MPI_CHAR, 0, MPI_COMM_WORLD);
  return out;
}

std::int64_t Ranks::report(const SlotReport& r) const {
  std::int64_t message[4] = {r.case_index, r.state, r.wall_ms, r.wants_more};
  MPI_Send(message, 4, MPI_INT64_T, 0, kReportTag, MPI_COMM_WORLD);
  if (!r.wants_more) return -1;
  std::int64_t index = -1;
  MPI_Recv(&index, 1, MPI_INT64_T, 0, kAssignTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return index;
}

bool Ranks::poll(SlotReport& r, int& from) const {
  if (!mpi_) return false;
  int waiting = 0;
  MPI_Status status;
  MPI_Iprobe(MPI_ANY_SOURCE, kReportTag, MPI_COMM_WORLD, &waiting, &status);
  if (!waiting) return false;
  std::int64_t message[4];
  MPI_Recv(message, 4, MPI_INT64_T, status.MPI_SOURCE, kReportTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  r = SlotReport{message[0], message[1], message[2], message[3]};
  from = status.MPI_SOURCE;
  return true;
}

void Ranks::assign(int to, std::int64_t case_index) const {
  MPI_Send(&case_index, 1, MPI_INT64_T, to, kAssignTag, MPI_COMM_WORLD);
}

void Ranks::abort(int code) const {
  if (mpi_) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

std::string host_name() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

}  // namespace sheetflow::app
