// Bodies cut into one contiguous part per thread with about equal numbers of mobile bodies. Fixed bodies
// cost the integrator nothing, and a bed built bottom-up has all of them in the first part, so an even cut
// by count leaves the first thread waiting at every barrier of the step (docs/PERFORMANCE.md, session 8).
// Every per-body and per-ball pass of the step uses this one cut (balls: those of the part's bodies), so a
// thread finds its bodies' state in its own core's cache, not in the other's (session 11).
#pragma once

#include <cstddef>
#include <vector>

#include "sheetflow/parallel/thread_part.hpp"
#include "sheetflow/world/world.hpp"

namespace sheetflow {

class BodySplit {
 public:
  // Plans `parts` ranges over the bodies of b (their fixed/mobile status is what counts).
  void plan(const Bodies& b, std::size_t parts) {
    const std::size_t n = b.size();
    std::size_t mobile = 0;
    for (std::size_t i = 0; i < n; ++i) mobile += b.inv_mass[i] != 0.0;
    cuts_.assign(parts + 1, n);
    cuts_[0] = 0;
    std::size_t seen = 0, part = 1;
    for (std::size_t i = 0; i < n && part < parts; ++i) {
      seen += b.inv_mass[i] != 0.0;
      while (part < parts && seen * parts >= mobile * part) cuts_[part++] = i + 1;
    }
    // The balls of each part's bodies, where the bodies' balls lie in body order (as the world builder puts
    // them); otherwise an even cut of the balls (any cut of them is correct, only less cache-local).
    const std::size_t nb = b.first_ball.empty() ? 0 : b.first_ball.back() + b.ball_count.back();
    bool in_order = true;
    for (std::size_t i = 0; i + 1 < n && in_order; ++i) in_order = b.first_ball[i] + b.ball_count[i] == b.first_ball[i + 1];
    in_order = in_order && (n == 0 || b.first_ball[0] == 0);
    ball_cuts_.assign(parts + 1, nb);
    for (std::size_t p = 0; p < parts; ++p)
      ball_cuts_[p] = !in_order ? nb * p / parts : cuts_[p] < n ? b.first_ball[cuts_[p]] : nb;
  }
  // This thread's [begin, end) of n bodies; an even cut by count if the plan is for another team or n.
  std::size_t begin(const ThreadPart& me, std::size_t n) const {
    return fits(me, n) ? cuts_[me.index] : me.begin(n);
  }
  std::size_t end(const ThreadPart& me, std::size_t n) const {
    return fits(me, n) ? cuts_[me.index + 1] : me.end(n);
  }
  // This thread's [begin, end) of nb balls: those of its bodies; an even cut if the plan is for another team
  // or ball count.
  std::size_t ball_begin(const ThreadPart& me, std::size_t nb) const {
    return fits_balls(me, nb) ? ball_cuts_[me.index] : me.begin(nb);
  }
  std::size_t ball_end(const ThreadPart& me, std::size_t nb) const {
    return fits_balls(me, nb) ? ball_cuts_[me.index + 1] : me.end(nb);
  }

 private:
  bool fits(const ThreadPart& me, std::size_t n) const { return cuts_.size() == me.count + 1 && cuts_.back() == n; }
  bool fits_balls(const ThreadPart& me, std::size_t nb) const {
    return ball_cuts_.size() == me.count + 1 && ball_cuts_.back() == nb;
  }
  std::vector<std::size_t> cuts_, ball_cuts_;
};

// The split of `split` if given, else the even one.
inline std::size_t part_begin(const BodySplit* split, const ThreadPart& me, std::size_t n) {
  return split ? split->begin(me, n) : me.begin(n);
}
inline std::size_t part_end(const BodySplit* split, const ThreadPart& me, std::size_t n) {
  return split ? split->end(me, n) : me.end(n);
}
inline std::size_t ball_part_begin(const BodySplit* split, const ThreadPart& me, std::size_t nb) {
  return split ? split->ball_begin(me, nb) : me.begin(nb);
}
inline std::size_t ball_part_end(const BodySplit* split, const ThreadPart& me, std::size_t nb) {
  return split ? split->ball_end(me, nb) : me.end(nb);
}

}  // namespace sheetflow
