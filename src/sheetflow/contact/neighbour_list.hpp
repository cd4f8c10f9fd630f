// Verlet list of candidate ball pairs with per-pair tangential-spring history (SPEC §3, detection).
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "sheetflow/contact/cell_list.hpp"
#include "sheetflow/contact/neighbour_scan.hpp"
#include "sheetflow/parallel/body_split.hpp"
#include "sheetflow/parallel/thread_part.hpp"
#include "sheetflow/world/world.hpp"

namespace sheetflow {

// Pairs (a, b), a < b, of balls of different bodies (not both frozen) whose surfaces are closer than the
// skin. Rebuilt only when some ball has moved more than half the skin since the last build. Pairs are
// kept sorted by (a, b), which lets a rebuild carry each surviving pair's spring across in one merge.
class NeighbourList {
 public:
  // skin (m) > 0; max_radius: largest ball radius (m).
  void configure(const World& world, double skin, double max_radius);
  // Rebuilds if needed; returns true if it did. threads: OpenMP threads of the skin check, each over the balls
  // of its part of `split` if given (else an even cut).
  bool update(const World& world, int threads = 1, const BodySplit* split = nullptr);
  // Builds the list from scratch, keeping the springs of pairs that stay. threads: OpenMP threads of the pair
  // search, each over the balls of its part of `split` if given (else an even cut); the list is the same
  // for any thread count.
  void rebuild(const World& world, int threads = 1, const BodySplit* split = nullptr);
  // The same, called by every thread of a parallel region (Simulation's step in one region), each searching
  // the pairs of its part of `split`; returns on every thread once the list is complete.
  void rebuild_part(const World& world, const ThreadPart& me, const BodySplit* split);
  // Has a ball of [begin, end) moved more than half the skin since the last build (or was the list built for
  // other balls)? The skin check of update() for one thread's part of the balls, on the calling thread.
  bool moved_beyond_half_skin(const World& world, std::size_t begin, std::size_t end) const;

  std::size_t size() const { return a_.size(); }
  const std::vector<std::uint32_t>& first() const { return a_; }
  const std::vector<std::uint32_t>& second() const { return b_; }
  std::vector<Vec3>& springs() { return spring_; }
  const std::vector<Vec3>& springs() const { return spring_; }
  // Rolling-moment history per pair (N m), kept (and carried across rebuilds) only after
  // keep_rolling_moments(); empty otherwise.
  void keep_rolling_moments() {
    keep_rolling_ = true;
    rolling_.assign(a_.size(), Vec3{});
  }
  std::vector<Vec3>& rolling_moments() { return rolling_; }
  const std::vector<Vec3>& rolling_moments() const { return rolling_; }
  std::uint64_t rebuild_count() const { return rebuilds_; }
  // The balls of mobile bodies that may touch wall `wall` before the next rebuild (surface within the skin
  // of it at the last build), in ball order. The others cannot reach it: they would first move more than
  // half the skin, which triggers a rebuild.
  const std::vector<std::uint32_t>& wall_candidates(std::size_t wall) const { return wall_balls_[wall]; }
  // wall_candidates from the build positions (after a rebuild, and after a checkpoint restores them).
  void derive_wall_candidates(const World& world);
  std::size_t walls_listed() const { return wall_balls_.size(); }
  // Was every ball, at the last build, its body's only ball, at the body's centre of mass and without a cap (a
  // bed of spheres)? The contact loop then gathers neither offsets nor caps (pair_batch.hpp). False before a
  // build: the general loop, right for any ball.
  bool centred_balls() const { return centred_balls_; }
  // Where to cut the pairs into `parts` contiguous ranges of about equal work for the threaded contact loop:
  // parts + 1 indices from 0 to size(). A pair whose balls overlapped at the last build weighs
  // kContactPairWeight, one that did not weighs 1 (it is rejected by one distance test); with `split`, each
  // part's balls' wall candidates weigh kContactPairWeight each too (the part computes their wall contacts), and
  // the pairs are cut so that each part's sum comes out even. Computed from the list, its build positions and
  // the split only, so it is the same after a checkpoint is restored.
  // With `split` (the step's cut of the bodies and balls among `parts` threads) it also lists each part's
  // foreign bodies (cut_foreign_bodies).
  const std::vector<std::size_t>& balanced_cuts(const World& world, std::size_t parts,
                                                const BodySplit* split = nullptr);
  // With balanced_cuts (the same call computes both): for each part, the bodies [first, second) that its pairs
  // touch. In a bed numbered bottom-up a part's pairs reach only its own layers and one beyond, so the
  // threaded contact loop zeroes and sums this span of its force arrays, not every body.
  const std::vector<std::pair<std::size_t, std::size_t>>& cut_body_spans() const { return cut_spans_; }
  // With balanced_cuts given a split: for each part, in increasing order, the bodies outside the part's own
  // bodies that its pairs or its balls' wall contacts can touch (empty without a split). A few bodies out of
  // place stretch a part's span over most of the other part's bodies, while it touches only a layer of them:
  // the threaded contact loop zeroes and sums just these (docs/PERFORMANCE.md, session 25).
  const std::vector<std::vector<std::uint32_t>>& cut_foreign_bodies() const { return foreign_; }
  void forget_cuts() { cuts_.clear(); }
  static constexpr std::size_t kContactPairWeight = 10;
  double skin() const { return skin_; }

 private:
  bool needs_rebuild(const World& world, int threads, const BodySplit* split) const;
  // rebuild in three parts: the cells binned and `parts` part lists cleared; each part's pairs searched (any
  // part on any thread); the parts joined in order and merged with the old list's springs.
  void begin_rebuild(const World& world, std::size_t parts);
  void find_part_pairs(const World& world, const ThreadPart& me, const BodySplit* split);
  void finish_rebuild(const World& world, std::size_t parts);
  // The pairs (i, j), i in [i0, i1), of the binned balls, sorted by (i, j), into out_a and out_b.
  void find_pairs(const World& world, std::uint32_t i0, std::uint32_t i1, std::vector<std::uint32_t>& out_a,
                  std::vector<std::uint32_t>& out_b, std::vector<std::uint32_t>& candidates) const;
  friend struct CheckpointAccess;  // io/checkpoint.cpp: exact save and restore

  CellList cells_;
  BinnedBalls items_;  // the binned balls in the cells' item order
  double skin_ = 0.0;
  std::vector<std::uint32_t> a_, b_;
  std::vector<Vec3> spring_;
  bool keep_rolling_ = false;
  std::vector<Vec3> rolling_;
  std::vector<Vec3> position_at_build_;
  std::vector<std::vector<std::uint32_t>> wall_balls_;  // [wall]
  bool centred_balls_ = false;
  void note_ball_shapes(const World& world);  // sets centred_balls_ from the world's balls
  // Scratch, kept to avoid allocation on rebuild.
  std::vector<std::uint32_t> new_a_, new_b_;
  std::vector<std::vector<std::uint32_t>> part_a_, part_b_, part_candidates_;  // [thread]
  std::vector<Vec3> new_spring_, new_rolling_;
  std::uint64_t rebuilds_ = 0;
  std::vector<std::size_t> cuts_;  // cache of balanced_cuts; cleared by a rebuild or a restore
  std::vector<std::pair<std::size_t, std::size_t>> cut_spans_;  // [part]: bodies its pairs touch
  std::vector<std::vector<std::uint32_t>> foreign_;  // [part]: bodies outside it that it touches
  std::vector<std::size_t> foreign_split_;           // body then ball cuts of the split cuts_, foreign_ are for
  std::vector<std::uint8_t> foreign_mark_;           // scratch of list_foreign_bodies: [body]
  // foreign_ and foreign_split_ for the current cuts_ and `split`.
  void list_foreign_bodies(const World& world, std::size_t parts, const BodySplit* split);
  // Were cuts_ and foreign_ made for this team and `split` (its cuts as they are now)?
  bool listed_for(const World& world, std::size_t parts, const BodySplit* split) const;
  // Entry k of foreign_split_: the body cuts, then the ball cuts, of `split` for `parts`.
  static std::size_t split_cut(const BodySplit& split, std::size_t k, std::size_t parts, std::size_t n,
                               std::size_t nb);
  std::vector<std::size_t> part_wall_work_;  // scratch of balanced_cuts
};

}  // namespace sheetflow
