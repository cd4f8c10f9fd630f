// Rank 0's hand-out loop and the other ranks' ask-run-report loop, both polling their children.
#include "sheetflow/app/sweep_schedule.hpp"

#include <sys/wait.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <deque>
#include <thread>

#include "sheetflow/app/case_process.hpp"
#include "sheetflow/app/stop_signal.hpp"

namespace sheetflow::app {

namespace {

namespace fs = std::filesystem;

// The cases one sweep process is running, and what it does when one ends or a stop signal comes.
class Slots {
 public:
  Slots(const SweepPlan& plan, const fs::path& dir, const Ranks& ranks)
      : plan_(plan), dir_(dir), args_(case_arguments(plan.settings)), rank_(ranks.rank()), host_(host_name()) {}

  std::size_t running() const { return running_.size(); }
  bool full() const { return running_.size() >= plan_.settings.workers; }

  void start(std::size_t index) {
    running_.push_back(start_case(case_folder(dir_, plan_.cases[index].name), index, args_, rank_, host_));
  }

  // A case that has ended, with its recorded status, if any has.
  bool reap(std::size_t& index, CaseStatus& status) {
    for (auto it = running_.begin(); it != running_.end(); ++it) {
      int wait_status = 0;
      if (::waitpid(it->pid, &wait_status, WNOHANG) != it->pid) continue;
      index = it->index;
      status = finish_case(*it, wait_status, plan_.settings.command);
      running_.erase(it);
      return true;
    }
    return false;
  }

  // Once: the signal on to the running cases (under a batch system they may have had it already).
  bool forward_stop() {
    if (!StopOnSignal::requested() || forwarded_) return false;
    forwarded_ = true;
    for (const CaseProcess& p : running_) ::kill(p.pid, StopOnSignal::signal_number());
    return true;
  }
  bool stopping() const { return forwarded_; }

 private:
  const SweepPlan& plan_;
  fs::path dir_;
  std::vector<std::string> args_;
  int rank_;
  std::string host_;
  std::vector<CaseProcess> running_;
  bool forwarded_ = false;
};

void idle() {
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
}

std::int64_t milliseconds(double seconds) {
  return static_cast<std::int64_t>(1000.0 * seconds);
}

void tell(bool quiet, std::size_t ended, std::size_t total, const std::string& name, CaseState state, int rank,
          double seconds) {
  if (quiet) return;
  std::fprintf(stderr, "sweep: [%zu/%zu] %s %s (rank %d, %.1f s)\n", ended, total, name.c_str(),
               state_name(state).c_str(), rank, seconds);
}

}  // namespace

ScheduleOutcome run_schedule(const SweepPlan& plan, const fs::path& dir, const std::vector<std::size_t>& todo,
                             const Ranks& ranks, bool quiet,
                             const std::function<void(std::size_t, CaseState)>& on_end) {
  ScheduleOutcome outcome;
  StopOnSignal stop_on_signal;
  Slots slots(plan, dir, ranks);
  std::size_t index = 0;
  CaseStatus status;

  if (ranks.rank() != 0) {
    // Ask for a case for every slot; each slot closes when rank 0 has no more or a stop signal came.
    const auto ask = [&](SlotReport r) {
      r.wants_more = slots.stopping() ? 0 : 1;
      const std::int64_t next = ranks.report(r);
      if (next >= 0) slots.start(static_cast<std::size_t>(next));
    };
    for (unsigned k = 0; k < plan.settings.workers; ++k) ask(SlotReport{});
    while (slots.running() > 0) {
      slots.forward_stop();
      if (slots.reap(index, status))
        ask(SlotReport{static_cast<std::int64_t>(index), static_cast<std::int64_t>(status.state),
                       milliseconds(status.wall_seconds), 1});
      else
        idle();
    }
    outcome.stop_signal = StopOnSignal::signal_number();
    return outcome;
  }

  std::deque<std::size_t> queue(todo.begin(), todo.end());
  std::size_t remote_slots = static_cast<std::size_t>(ranks.size() - 1) * plan.settings.workers, ended = 0;
  const auto record = [&](std::size_t i, CaseState state, int rank, double seconds) {
    ++ended;
    if (state == CaseState::done)
      ++outcome.done;
    else if (state == CaseState::failed)
      ++outcome.failed;
    else
      ++outcome.interrupted;
    tell(quiet, ended, todo.size(), plan.cases[i].name, state, rank, seconds);
    if (state == CaseState::failed && !quiet) {
      const auto s = read_case_status(case_folder(dir, plan.cases[i].name));
      if (s) std::fprintf(stderr, "sweep:   %s\n", s->error.c_str());
    }
    on_end(i, state);
  };
  for (;;) {
    if (slots.forward_stop()) queue.clear();
    bool busy = false;
    while (!slots.full() && !queue.empty()) {
      slots.start(queue.front());
      queue.pop_front();
      busy = true;
    }
    if (slots.reap(index, status)) {
      record(index, status.state, 0, status.wall_seconds);
      busy = true;
    }
    SlotReport r;
    int from = 0;
    while (ranks.poll(r, from)) {
      busy = true;
      if (r.case_index >= 0)
        record(static_cast<std::size_t>(r.case_index), static_cast<CaseState>(r.state), from,
               static_cast<double>(r.wall_ms) / 1000.0);
      if (!r.wants_more) {
        --remote_slots;
        continue;
      }
      const std::int64_t next = queue.empty() ? -1 : static_cast<std::int64_t>(queue.front());
      if (!queue.empty()) queue.pop_front();
      if (next < 0) --remote_slots;
      ranks.assign(from, next);
    }
    if (queue.empty() && slots.running() == 0 && remote_slots == 0) break;
    if (!busy) idle();
  }
  outcome.stop_signal = StopOnSignal::signal_number();
  return outcome;
}

}  // namespace sheetflow::app
