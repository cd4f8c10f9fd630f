// Cell-list construction of the Verlet pair list and the history-preserving merge on rebuild.
#include "sheetflow/contact/neighbour_list.hpp"

#include <algorithm>
#include <atomic>
#include <stdexcept>

#include "sheetflow/parallel/thread_part.hpp"
#include "sheetflow/parallel/wide_simd.hpp"

namespace sheetflow {

void NeighbourList::configure(const World& w, double skin, double max_radius) {
  if (!(skin > 0.0)) throw std::invalid_argument("neighbour skin must be positive");
  skin_ = skin;
  // Half-size cells scan fewer balls one at a time; whole-range cells give the AVX-512 search longer runs of them
  // (eight at a time), which is quicker there (docs/PERFORMANCE.md, session 32). The same list either way.
  cells_.configure(w.box, 2.0 * max_radius + skin, wide_simd_available() ? 1 : 2);
  a_.clear();
  b_.clear();
  spring_.clear();
  rolling_.clear();
  position_at_build_.clear();
  wall_balls_.clear();
}

bool NeighbourList::moved_beyond_half_skin(const World& w, std::size_t begin, std::size_t end) const {
  const auto& p = w.balls.position;
  if (position_at_build_.size() != p.size()) return true;
  const double limit2 = 0.25 * skin_ * skin_;
  const PeriodicImage image = w.box.image();
  // Blocks of 64 balls without an exit inside, so that the test vectorizes; the answer is the same.
  constexpr std::size_t block = 64;
  for (std::size_t i0 = begin; i0 < end; i0 += block) {
    const std::size_t i1 = std::min(end, i0 + block);
    int moved = 0;
    for (std::size_t i = i0; i < i1; ++i)
      moved |= static_cast<int>(norm2(image(p[i] - position_at_build_[i])) > limit2);
    if (moved != 0) return true;
  }
  return false;
}

bool NeighbourList::needs_rebuild(const World& w, int threads, const BodySplit* split) const {
  const std::size_t n = w.balls.size();
  if (position_at_build_.size() != n) return true;
  std::atomic<bool> moved{false};
  on_each_thread(threads, [&](const ThreadPart me) {
    if (moved_beyond_half_skin(w, ball_part_begin(split, me, n), ball_part_end(split, me, n)))
      moved.store(true, std::memory_order_relaxed);
  });
  return moved.load(std::memory_order_relaxed);
}

bool NeighbourList::update(const World& w, int threads, const BodySplit* split) {
  if (!needs_rebuild(w, threads, split)) return false;
  rebuild(w, threads, split);
  return true;
}

void NeighbourList::find_pairs(const World& w, std::uint32_t i0, std::uint32_t i1, std::vector<std::uint32_t>& out_a,
                               std::vector<std::uint32_t>& out_b, std::vector<std::uint32_t>& candidates) const {
  const auto& balls = w.balls;
  const PeriodicImage image = w.box.image();
  const bool wide = wide_simd_available();
  out_a.clear();
  out_b.clear();
  for (std::uint32_t i = i0; i < i1; ++i) {
    SearchingBall s;
    s.ball = i, s.body = balls.body[i], s.frozen = w.bodies.frozen(s.body);
    s.position = balls.position[i], s.radius = balls.radius[i];
    int cx, cy, cz;
    cells_.coords(cells_.cell_of(w.box, s.position), cx, cy, cz);
    // The neighbour cells' runs of items. Cells along x are consecutive in the items: a row of the stencil is
    // one run, or two where it wraps round the periodic x.
    StencilRuns runs;
    std::size_t total = 0;
    const int nx = cells_.nx(), ny = cells_.ny(), around = cells_.stencil();
    const auto add_run = [&](int first_cell, int last_cell) {
      runs.begin[runs.count] = cells_.start(first_cell);
      runs.end[runs.count] = cells_.start(last_cell + 1);
      total += runs.end[runs.count] - runs.begin[runs.count];
      ++runs.count;
    };
    for (int z = std::max(cz - around, 0); z <= std::min(cz + around, cells_.nz() - 1); ++z) {
      for (int dy = -around; dy <= around; ++dy) {
        const int y = (cy + dy + ny) % ny;
        const int x0 = cx - around, x1 = cx + around;  // nx >= 2 around + 1: each cell once
        if (x0 < 0) {
          add_run(cells_.cell_index(x0 + nx, y, z), cells_.cell_index(nx - 1, y, z));
          add_run(cells_.cell_index(0, y, z), cells_.cell_index(x1, y, z));
        } else if (x1 >= nx) {
          add_run(cells_.cell_index(x0, y, z), cells_.cell_index(nx - 1, y, z));
          add_run(cells_.cell_index(0, y, z), cells_.cell_index(x1 - nx, y, z));
        } else {
          add_run(cells_.cell_index(x0, y, z), cells_.cell_index(x1, y, z));
        }
      }
    }
    if (candidates.size() < total + kWideSimdLanes) candidates.resize(total + kWideSimdLanes);
    std::uint32_t* kept = candidates.data();
#if SHEETFLOW_WIDE_SIMD
    const std::size_t n = wide ? keep_neighbours_wide(items_, runs, s, skin_, image, kept)
                               : keep_neighbours(items_, runs, s, skin_, image, kept);
#else
    (void)wide;
    const std::size_t n = keep_neighbours(items_, runs, s, skin_, image, kept);
#endif
    std::sort(kept, kept + n);
    out_a.insert(out_a.end(), n, i);
    out_b.insert(out_b.end(), kept, kept + n);
  }
}

// Each thread searches the pairs of its part of the first balls; the parts, concatenated in thread order,
// are the one-thread list exactly (sorted by (a, b)), whatever the thread count.
void NeighbourList::begin_rebuild(const World& w, std::size_t parts) {
  cells_.bin(w.box, w.balls.position);
  const std::vector<std::uint32_t>& items = cells_.items();
  items_.resize(items.size());
  for (std::size_t k = 0; k < items.size(); ++k) {
    const std::uint32_t j = items[k];
    const Vec3 p = w.balls.position[j];
    items_.x[k] = p.x, items_.y[k] = p.y, items_.z[k] = p.z;
    items_.radius[k] = w.balls.radius[j];
    items_.ball[k] = j;
    items_.body[k] = w.balls.body[j];
    items_.frozen[k] = w.bodies.frozen(w.balls.body[j]) ? 1 : 0;
  }
  if (part_a_.size() < parts) {
    part_a_.resize(parts);
    part_b_.resize(parts);
    part_candidates_.resize(parts);
  }
  for (std::size_t t = 0; t < parts; ++t) {  // a smaller team than asked leaves some parts unused: empty
    part_a_[t].clear();
    part_b_[t].clear();
  }
}

void NeighbourList::find_part_pairs(const World& w, const ThreadPart& me, const BodySplit* split) {
  const std::size_t n = w.balls.size(), t = me.index;
  // Filled on this thread's stack (their storage kept between builds): the parts' vectors side by side would
  // share cache lines, and every push_back writes its vector's end.
  std::vector<std::uint32_t> a, b, candidates;
  a.swap(part_a_[t]);
  b.swap(part_b_[t]);
  candidates.swap(part_candidates_[t]);
  find_pairs(w, static_cast<std::uint32_t>(ball_part_begin(split, me, n)),
             static_cast<std::uint32_t>(ball_part_end(split, me, n)), a, b, candidates);
  part_a_[t].swap(a);
  part_b_[t].swap(b);
  part_candidates_[t].swap(candidates);
}

void NeighbourList::finish_rebuild(const World& w, std::size_t parts) {
  new_a_.clear();
  new_b_.clear();
  for (std::size_t t = 0; t < parts; ++t) {
    new_a_.insert(new_a_.end(), part_a_[t].begin(), part_a_[t].end());
    new_b_.insert(new_b_.end(), part_b_[t].begin(), part_b_[t].end());
  }

  // Merge: both lists are sorted by (a, b); pairs present in both keep their spring.
  new_spring_.assign(new_a_.size(), Vec3{});
  new_rolling_.assign(keep_rolling_ ? new_a_.size() : 0, Vec3{});
  std::size_t o = 0;
  for (std::size_t k = 0; k < new_a_.size() && o < a_.size(); ++k) {
    while (o < a_.size() && (a_[o] < new_a_[k] || (a_[o] == new_a_[k] && b_[o] < new_b_[k]))) ++o;
    if (o < a_.size() && a_[o] == new_a_[k] && b_[o] == new_b_[k]) {
      new_spring_[k] = spring_[o];
      if (keep_rolling_) new_rolling_[k] = rolling_[o];
    }
  }
  a_.swap(new_a_);
  b_.swap(new_b_);
  spring_.swap(new_spring_);
  rolling_.swap(new_rolling_);
  position_at_build_ = w.balls.position;
  derive_wall_candidates(w);
  note_ball_shapes(w);
  ++rebuilds_;
  cuts_.clear();
}

void NeighbourList::rebuild(const World& w, int threads, const BodySplit* split) {
  const auto parts = static_cast<std::size_t>(std::max(threads, 1));
  begin_rebuild(w, parts);
  on_each_thread(threads, [&](const ThreadPart me) { find_part_pairs(w, me, split); });
  finish_rebuild(w, parts);
}

void NeighbourList::rebuild_part(const World& w, const ThreadPart& me, const BodySplit* split) {
#pragma omp single
  begin_rebuild(w, me.count);
  // (the single's end is a barrier: the cells are binned before any thread searches them)
  find_part_pairs(w, me, split);
#pragma omp barrier
#pragma omp single
  finish_rebuild(w, me.count);
}

void NeighbourList::note_ball_shapes(const World& w) {
  const auto& balls = w.balls;
  centred_balls_ = true;
  for (std::size_t i = 0; i < balls.size() && centred_balls_; ++i)
    centred_balls_ = balls.offset[i] == Vec3{} && balls.cap_side[i] == 0 && w.bodies.ball_count[balls.body[i]] == 1;
}

void NeighbourList::derive_wall_candidates(const World& w) {
  foreign_split_.clear();  // the foreign bodies include the parts' wall contacts
  wall_balls_.resize(w.walls.size());
  const bool built = position_at_build_.size() == w.balls.size();
  for (std::size_t wi = 0; wi < w.walls.size(); ++wi) {
    const Wall& wall = w.walls[wi];
    auto& near = wall_balls_[wi];
    near.clear();
    for (std::uint32_t i = 0; i < w.balls.size(); ++i) {
      if (w.bodies.frozen(w.balls.body[i])) continue;
      // Without build positions (never built) every mobile ball is a candidate.
      if (!built || dot(position_at_build_[i] - wall.point, wall.normal) < w.balls.radius[i] + skin_) near.push_back(i);
    }
  }
}

const std::vector<std::size_t>& NeighbourList::balanced_cuts(const World& w, std::size_t parts,
                                                             const BodySplit* split) {
  const bool same_split = listed_for(w, parts, split);
  if (cuts_.size() == parts + 1 && cuts_.back() == a_.size() && same_split) return cuts_;
  const std::size_t n = a_.size(), nb = w.balls.size();
  const bool built_here = position_at_build_.size() == w.balls.size();
  const PeriodicImage image = w.box.image();
  const auto weight = [&](std::size_t p) -> std::size_t {
    if (!built_here) return 1;
    const double reach = w.balls.radius[a_[p]] + w.balls.radius[b_[p]];
    const bool touching = norm2(image(position_at_build_[b_[p]] - position_at_build_[a_[p]])) < reach * reach;
    return touching ? kContactPairWeight : 1;
  };
  // Each part also computes the wall contacts of its own balls (with the split), about a touching pair's work
  // each: a bed on a floor has them all in the first part. The pairs are cut so that each part's pairs and wall
  // contacts together come out even.
  part_wall_work_.assign(parts + 1, 0);  // [part + 1]: the wall work of the parts before it
  if (split)
    for (const auto& near : wall_balls_)
      for (std::size_t t = 0; t < parts; ++t) {
        const ThreadPart part{t, parts};
        const auto first = std::lower_bound(near.begin(), near.end(), split->ball_begin(part, nb));
        const auto last = std::lower_bound(first, near.end(), split->ball_end(part, nb));
        part_wall_work_[t + 1] += kContactPairWeight * static_cast<std::size_t>(last - first);
      }
  for (std::size_t t = 0; t < parts; ++t) part_wall_work_[t + 1] += part_wall_work_[t];
  std::size_t total = part_wall_work_[parts];
  for (std::size_t p = 0; p < n; ++p) total += weight(p);
  cuts_.assign(parts + 1, n);
  cuts_[0] = 0;
  // Cut k falls before the first pair at which the pairs so far and the walls of parts 0 .. k-1 reach k / parts of
  // the work.
  std::size_t sum = 0, part = 1;
  for (std::size_t p = 0; p <= n && part < parts; ++p) {
    while (part < parts && (sum + part_wall_work_[part]) * parts >= total * part) cuts_[part++] = p;
    if (p < n) sum += weight(p);
  }
  cut_spans_.assign(parts, {0, 0});
  const auto& body = w.balls.body;
  for (std::size_t t = 0; t < parts; ++t) {
    std::size_t lo = w.bodies.size(), hi = 0;
    for (std::size_t p = cuts_[t]; p < cuts_[t + 1]; ++p) {
      lo = std::min<std::size_t>({lo, body[a_[p]], body[b_[p]]});
      hi = std::max<std::size_t>({hi, body[a_[p]] + std::size_t{1}, body[b_[p]] + std::size_t{1}});
    }
    if (lo < hi) cut_spans_[t] = {lo, hi};
  }
  list_foreign_bodies(w, parts, split);
  return cuts_;
}

bool NeighbourList::listed_for(const World& w, std::size_t parts, const BodySplit* split) const {
  const std::size_t n = w.bodies.size(), nb = w.balls.size();
  // The body cuts then the ball cuts of `split` for this team: entry k of 2 (parts + 1). Compared in place:
  // this runs every step.
  const std::size_t keys = split ? 2 * (parts + 1) : 0;
  if (foreign_split_.size() != keys || foreign_.size() != (split ? parts : 0)) return false;
  for (std::size_t k = 0; k < keys; ++k)
    if (foreign_split_[k] != split_cut(*split, k, parts, n, nb)) return false;
  return true;
}

std::size_t NeighbourList::split_cut(const BodySplit& split, std::size_t k, std::size_t parts, std::size_t n,
                                     std::size_t nb) {
  const std::size_t t = k % (parts + 1);
  if (k <= parts) return t < parts ? split.begin({t, parts}, n) : n;
  return t < parts ? split.ball_begin({t, parts}, nb) : nb;
}

void NeighbourList::list_foreign_bodies(const World& w, std::size_t parts, const BodySplit* split) {
  const std::size_t n = w.bodies.size(), nb = w.balls.size();
  const std::size_t keys = split ? 2 * (parts + 1) : 0;
  foreign_split_.resize(keys);
  for (std::size_t k = 0; k < keys; ++k) foreign_split_[k] = split_cut(*split, k, parts, n, nb);
  foreign_.resize(split ? parts : 0);
  const auto& body = w.balls.body;
  // Each part's foreign bodies marked, then collected in body order: sorted and each once, without sorting the
  // thousands of pair ends that name them.
  foreign_mark_.assign(n, 0);
  for (std::size_t t = 0; t < foreign_.size(); ++t) {
    const std::size_t i0 = foreign_split_[t], i1 = foreign_split_[t + 1];
    const std::size_t b0 = foreign_split_[parts + 1 + t], b1 = foreign_split_[parts + 2 + t];
    std::vector<std::uint32_t>& out = foreign_[t];
    out.clear();
    const auto mark = [&](std::uint32_t ball) { foreign_mark_[body[ball]] = 1; };
    for (std::size_t p = cuts_[t]; p < cuts_[t + 1]; ++p) mark(a_[p]), mark(b_[p]);
    for (const auto& near : wall_balls_)
      for (const std::uint32_t ball : near)
        if (ball >= b0 && ball < b1) mark(ball);
    for (std::size_t i = 0; i < n; ++i) {
      if (foreign_mark_[i] != 0 && (i < i0 || i >= i1)) out.push_back(static_cast<std::uint32_t>(i));
      foreign_mark_[i] = 0;
    }
  }
}

}  // namespace sheetflow
