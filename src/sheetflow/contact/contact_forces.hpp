// The one generic contact loop: ball pairs and ball-wall contacts evaluated by any contact-law evaluator
// (a template parameter, inlined: no per-contact virtual call). SPEC §3.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#include "sheetflow/contact/laws/hertz_mindlin.hpp"
#include "sheetflow/contact/laws/linear_spring_dashpot.hpp"
#include "sheetflow/contact/neighbour_list.hpp"
#include "sheetflow/contact/pair_batch.hpp"
#include "sheetflow/parallel/body_split.hpp"
#include "sheetflow/parallel/thread_part.hpp"
#include "sheetflow/world/world.hpp"

namespace sheetflow {

struct ContactOptions {
  bool hidden_cap_filter = true;  // drop contacts on caps hidden inside the sibling ball (SPEC §3 [choice])
};

struct ContactStats {
  std::uint64_t contacts = 0;        // active ball-ball and ball-wall contacts
  std::uint64_t wall_contacts = 0;   // of which with walls
  std::uint64_t hidden_dropped = 0;  // overlaps dropped by the hidden-cap filter
  std::uint64_t mobile_ends = 0;     // contacts counted once per mobile body they touch (coordination)
  double max_overlap_ratio = 0.0;    // largest overlap / diameter of the smaller ball
  double max_overlap_m = 0.0;
  std::uint32_t max_overlap_ball = 0;
  Vec3 force_from_fixed{};           // N: total force of fixed balls and walls on mobile bodies (momentum in)
};

// Tangential-spring (and, with rolling resistance, rolling-moment) history of every (ball, wall) pair,
// wall-major.
struct WallHistory {
  std::vector<Vec3> spring;
  std::vector<Vec3> rolling;  // empty without rolling resistance
  void resize(std::size_t walls, std::size_t balls, bool with_rolling = false) {
    spring.assign(walls * balls, Vec3{});
    rolling.assign(with_rolling ? walls * balls : 0, Vec3{});
  }
};

namespace detail {

// Is the contact point (arm from the body's CM) on the visible part of ball k?
inline bool on_visible_cap(const World& w, std::uint32_t k, std::uint32_t body, const Vec3& arm) {
  const int side = w.balls.cap_side[k];
  return side == 0 || side * (dot(w.bodies.axis[body], arm) - w.balls.cap_plane[k]) >= 0.0;
}

inline void track_overlap(ContactStats& s, double overlap, double diameter, std::uint32_t ball) {
  const double r = overlap / diameter;
  if (r > s.max_overlap_ratio) {
    s.max_overlap_ratio = r;
    s.max_overlap_m = overlap;
    s.max_overlap_ball = ball;
  }
}

}  // namespace detail

// Per-thread force and torque accumulators of the threaded contact loop, kept between steps.
struct ContactScratch {
  std::vector<std::vector<Vec3>> force, torque;  // [thread][body], valid over span[thread]
  std::vector<std::pair<std::size_t, std::size_t>> span;  // [thread]: the bodies [first, second) it zeroed
  std::vector<ContactStats> stats;               // [thread]
};

namespace detail {

inline void merge(ContactStats& into, const ContactStats& s) {
  into.contacts += s.contacts;
  into.wall_contacts += s.wall_contacts;
  into.hidden_dropped += s.hidden_dropped;
  into.mobile_ends += s.mobile_ends;
  if (s.max_overlap_ratio > into.max_overlap_ratio) {  // ties keep the earlier part: deterministic
    into.max_overlap_ratio = s.max_overlap_ratio;
    into.max_overlap_m = s.max_overlap_m;
    into.max_overlap_ball = s.max_overlap_ball;
  }
  into.force_from_fixed += s.force_from_fixed;
}

// The contacts of pairs [pair_begin, pair_end), their forces and torques added into force[] and torque[]
// (indexed by body), in list order. The law runs a batch of touching pairs at a time (pair_batch.hpp).
// Rolling: the law's rolling moment too (a template parameter, so that the default, without it, pays
// nothing per contact). Walls are a separate function, accumulate_walls.
template <bool Rolling, class Law>
void accumulate_pairs(World& w, NeighbourList& list, const Law& law, const ContactOptions& opt, double dt,
                      std::size_t pair_begin, std::size_t pair_end, Vec3* force, Vec3* torque, ContactStats& stats) {
  const auto& bodies = w.bodies;
  Vec3* springs = list.springs().data();
  Vec3* rolling = Rolling ? list.rolling_moments().data() : nullptr;
  PairBatch b;
  const bool wide = wide_simd_available();
  const bool centred = list.centred_balls();  // a bed of spheres: the shorter gather (pair_batch.hpp)
  std::size_t settled = pair_begin;  // history of the pairs before this one is settled
  const auto clear_apart = [&](std::size_t upto) {  // pairs apart keep no history
    for (; settled < upto; ++settled) {
      springs[settled] = Vec3{};
      if constexpr (Rolling) rolling[settled] = Vec3{};
    }
  };
  const std::uint32_t* first = list.first().data();
  const std::uint32_t* second = list.second().data();
  // One batch from pair p on, its three passes in one form; returns the next pair to test.
  const auto next_batch = [&]<bool Centred>(std::size_t p, std::bool_constant<Centred>) {
    const std::size_t next = fill_touching_in_form<Centred>(wide, w, first, second, p, pair_end, b);
    gather_touching_in_form<Centred>(wide, w, first, second, springs, !Centred && opt.hidden_cap_filter, b);
    batch_forces_in_form<Law, Centred>(wide, law, dt, b, springs);
    return next;
  };
  for (std::size_t p = pair_begin; p < pair_end;) {
    const std::size_t next = centred ? next_batch(p, std::true_type{}) : next_batch(p, std::false_type{});
    for (std::size_t k = 0; k < b.size; ++k) {
      clear_apart(b.pair[k]);
      ++settled;
      if (b.visible[k] == 0.0) {
        if constexpr (Rolling) rolling[b.pair[k]] = Vec3{};
        ++stats.hidden_dropped;
        continue;
      }
      const std::uint32_t bi = b.body_i[k], bj = b.body_j[k];
      const Vec3 f{b.fx[k], b.fy[k], b.fz[k]};
      force[bi] += f;
      torque[bi] += Vec3{b.tix[k], b.tiy[k], b.tiz[k]};
      force[bj] -= f;
      torque[bj] -= Vec3{b.tjx[k], b.tjy[k], b.tjz[k]};
      const double ri = b.ri[k], rj = b.rj[k];
      if constexpr (Rolling) {
        const Vec3 n{b.nx[k], b.ny[k], b.nz[k]};
        const Vec3 m = law.rolling_moment(rolling[b.pair[k]], n, bodies.angular_velocity[bi] - bodies.angular_velocity[bj],
                                          ri * rj / (ri + rj), -dot(f, n), dt);
        torque[bi] += m;
        torque[bj] -= m;
      }
      if (b.imi[k] == 0.0) stats.force_from_fixed -= f;
      else if (b.imj[k] == 0.0) stats.force_from_fixed += f;
      ++stats.contacts;
      stats.mobile_ends += (b.imi[k] != 0.0) + (b.imj[k] != 0.0);
      track_overlap(stats, b.overlap[k], 2.0 * std::min(ri, rj), b.ball_i[k]);
    }
    clear_apart(next);
    p = next;
  }
}

// Compiled once, in pair_contacts.cpp, with the flags its batched law needs to vectorize.
extern template void accumulate_pairs<false, LinearSpringDashpot>(World&, NeighbourList&, const LinearSpringDashpot&,
                                                                 const ContactOptions&, double, std::size_t,
                                                                 std::size_t, Vec3*, Vec3*, ContactStats&);
extern template void accumulate_pairs<true, LinearSpringDashpot>(World&, NeighbourList&, const LinearSpringDashpot&,
                                                                const ContactOptions&, double, std::size_t,
                                                                std::size_t, Vec3*, Vec3*, ContactStats&);
extern template void accumulate_pairs<false, HertzMindlin>(World&, NeighbourList&, const HertzMindlin&,
                                                          const ContactOptions&, double, std::size_t, std::size_t,
                                                          Vec3*, Vec3*, ContactStats&);

// The contacts of balls [ball_begin, ball_end) with every wall, added into force[] and torque[]. Only the
// list's wall candidates are visited: the other balls cannot touch a wall before the next rebuild, and their
// wall springs are zero (cleared the step they came apart, at least a step before they left the candidates).
template <bool Rolling, class Law>
void accumulate_walls(World& w, const NeighbourList& list, WallHistory& wall_history, const Law& law,
                      const ContactOptions& opt, double dt, std::uint32_t ball_begin, std::uint32_t ball_end,
                      Vec3* force, Vec3* torque, ContactStats& stats) {
  const auto& bodies = w.bodies;
  const auto& balls = w.balls;
  const std::size_t nb = balls.size();
  for (std::size_t wi = 0; wi < w.walls.size(); ++wi) {
    const Wall& wall = w.walls[wi];
    Vec3* wall_springs = wall_history.spring.data() + wi * nb;
    Vec3* wall_rolling = Rolling ? wall_history.rolling.data() + wi * nb : nullptr;
    const std::vector<std::uint32_t>& near = list.wall_candidates(wi);
    for (auto it = std::lower_bound(near.begin(), near.end(), ball_begin); it != near.end() && *it < ball_end; ++it) {
      const std::uint32_t i = *it;
      const std::uint32_t bi = balls.body[i];
      const double ri = balls.radius[i];
      const double gap = dot(balls.position[i] - wall.point, wall.normal);
      if (gap >= ri) {
        wall_springs[i] = Vec3{};
        if constexpr (Rolling) wall_rolling[i] = Vec3{};
        continue;
      }
      const double overlap = ri - gap;
      const Vec3 n = -wall.normal;  // from the ball into the wall
      const Vec3 arm = (balls.position[i] - bodies.position[bi]) + (ri - 0.5 * overlap) * n;
      if (opt.hidden_cap_filter && !on_visible_cap(w, i, bi, arm)) {
        wall_springs[i] = Vec3{};
        if constexpr (Rolling) wall_rolling[i] = Vec3{};
        ++stats.hidden_dropped;
        continue;
      }
      const Vec3 vc = bodies.velocity[bi] + cross(bodies.angular_velocity[bi], arm);
      const Vec3 f = law.force(overlap, n, vc, 1.0 / bodies.inv_mass[bi], wall_springs[i], dt, ri);
      force[bi] += f;
      torque[bi] += cross(arm, f);
      if constexpr (Rolling)
        torque[bi] += law.rolling_moment(wall_rolling[i], n, bodies.angular_velocity[bi], ri, -dot(f, n), dt);
      stats.force_from_fixed += f;
      ++stats.contacts;
      ++stats.wall_contacts;
      ++stats.mobile_ends;
      track_overlap(stats, overlap, 2.0 * ri, i);
    }
  }
}

}  // namespace detail

namespace detail {

// The threaded contact loop in three parts, so that a step can run it inside its own parallel region
// (Simulation::step). prepare: on one thread, before the region — the scratch sized for `threads`; returns the
// pair cuts (the list's cache, refreshed by balanced_cuts after a rebuild).
inline const std::vector<std::size_t>& prepare_threaded_contacts(World& w, NeighbourList& list, ContactScratch& s,
                                                                 std::size_t threads, const BodySplit* split) {
  if (list.walls_listed() != w.walls.size()) list.derive_wall_candidates(w);  // walls added since the build
  s.force.resize(threads);
  s.torque.resize(threads);
  s.stats.assign(threads, ContactStats{});
  s.span.assign(threads, {0, 0});
  return list.balanced_cuts(w, threads, split);
}

// On every thread of the team: its part of the pairs (cut by expected work, NeighbourList::balanced_cuts: a
// touching pair costs ~10 rejected ones, and in a bed numbered bottom-up the lower half of the list holds most
// of the contacts) and of the wall contacts into its own arrays; a barrier; then the sum, in thread order,
// for the bodies of its part of the step's cut, which it integrates next. A smaller team than planned splits
// evenly.
template <bool Rolling, class Law>
void threaded_contacts_part(World& w, NeighbourList& list, WallHistory& wall_history, const Law& law,
                            const ContactOptions& opt, double dt, ContactScratch& s,
                            const std::vector<std::size_t>& cuts, const ThreadPart& me, const BodySplit* split) {
  auto& bodies = w.bodies;
  const std::size_t n = bodies.size(), pairs = list.size();
  const auto nb = static_cast<std::uint32_t>(w.balls.size());
  const std::size_t t = me.index, used = me.count;
  auto& f = s.force[t];
  auto& tq = s.torque[t];
  f.resize(n);
  tq.resize(n);
  const bool as_planned = used + 1 == cuts.size() && cuts.back() == pairs;
  const auto b0 = static_cast<std::uint32_t>(ball_part_begin(split, me, nb));
  const auto b1 = static_cast<std::uint32_t>(ball_part_end(split, me, nb));
  // The bodies this part can touch: those of its pairs and of its balls near a wall. Only they are zeroed
  // here and summed after the barrier (a thread's arrays hold stale values elsewhere).
  std::pair<std::size_t, std::size_t> span = as_planned ? list.cut_body_spans()[t] : std::pair<std::size_t, std::size_t>{0, n};
  for (std::size_t wi = 0; wi < w.walls.size(); ++wi) {
    const std::vector<std::uint32_t>& near = list.wall_candidates(wi);
    for (auto it = std::lower_bound(near.begin(), near.end(), b0); it != near.end() && *it < b1; ++it) {
      const std::size_t body = w.balls.body[*it];
      span = span.first < span.second ? std::pair{std::min(span.first, body), std::max(span.second, body + 1)}
                                      : std::pair{body, body + 1};
    }
  }
  // With the foreign bodies listed for this team and cut (NeighbourList::cut_foreign_bodies), a part zeroes and
  // sums its own bodies within its span and only the listed ones of the others; otherwise the whole span.
  const std::size_t i0 = part_begin(split, me, n), i1 = part_end(split, me, n);
  const auto& foreign = list.cut_foreign_bodies();
  const bool listed = as_planned && foreign.size() == used;
  const auto zero = [&](std::size_t from, std::size_t to) {
    if (from >= to) return;
    std::fill(f.begin() + static_cast<std::ptrdiff_t>(from), f.begin() + static_cast<std::ptrdiff_t>(to), Vec3{});
    std::fill(tq.begin() + static_cast<std::ptrdiff_t>(from), tq.begin() + static_cast<std::ptrdiff_t>(to), Vec3{});
  };
  if (listed) {
    zero(std::max(i0, span.first), std::min(i1, span.second));
    for (const std::uint32_t i : foreign[t]) f[i] = Vec3{}, tq[i] = Vec3{};
  } else {
    zero(span.first, span.second);
  }
  s.span[t] = span;
  ContactStats mine;  // on this thread's stack: the parts' stats side by side would share cache lines
  accumulate_pairs<Rolling>(w, list, law, opt, dt, as_planned ? cuts[t] : me.begin(pairs),
                            as_planned ? cuts[t + 1] : me.end(pairs), f.data(), tq.data(), mine);
  accumulate_walls<Rolling>(w, list, wall_history, law, opt, dt, b0, b1, f.data(), tq.data(), mine);
  s.stats[t] = mine;
#pragma omp barrier
  if (!listed) {
    for (std::size_t i = i0; i < i1; ++i) {
      for (std::size_t k = 0; k < used; ++k) {
        if (i < s.span[k].first || i >= s.span[k].second) continue;  // part k touched no contact of body i
        bodies.force[i] += s.force[k][i];
        bodies.torque[i] += s.torque[k][i];
      }
    }
    return;
  }
  // Part by part in thread order, so that each body adds its parts' sums in the order above (a part skipped
  // here holds zeros for that body: the same values).
  for (std::size_t k = 0; k < used; ++k) {
    const auto add = [&](std::size_t i) {
      bodies.force[i] += s.force[k][i];
      bodies.torque[i] += s.torque[k][i];
    };
    if (k == t) {
      for (std::size_t i = std::max(i0, span.first); i < std::min(i1, span.second); ++i) add(i);
      continue;
    }
    const std::vector<std::uint32_t>& theirs = foreign[k];
    for (auto it = std::lower_bound(theirs.begin(), theirs.end(), i0); it != theirs.end() && *it < i1; ++it) add(*it);
  }
}

// After the region: the threads' statistics, in thread order.
inline ContactStats merged_contact_stats(const ContactScratch& s) {
  ContactStats stats;
  for (const ContactStats& part : s.stats) merge(stats, part);
  return stats;
}

}  // namespace detail

// Adds contact forces and torques (about each body's CM) into bodies.force / bodies.torque. One thread adds
// in list order, pairs then walls. With threads > 1 the pairs (by expected work, NeighbourList::balanced_cuts)
// and balls are cut into one contiguous part per thread, each accumulated apart and summed per body in thread
// order: the result depends on the thread count (round-off) but is repeatable for a given one. (Owner-computes,
// each thread adding into its own bodies and handing cross pairs over, was measured no faster on bottom-up beds
// and does extra work for every pair that crosses, half of them in a randomly numbered bed: docs/PERFORMANCE.md,
// session 7.) Rolling: add the law's rolling moments (the list and wall history must keep rolling history:
// NeighbourList::keep_rolling_moments).
template <bool Rolling = false, class Law>
ContactStats add_contact_forces(World& w, NeighbourList& list, WallHistory& wall_history, const Law& law,
                                const ContactOptions& opt, double dt, ContactScratch* scratch = nullptr,
                                int threads = 1, const BodySplit* split = nullptr) {
  auto& bodies = w.bodies;
  if (threads <= 1 || scratch == nullptr) {
    if (list.walls_listed() != w.walls.size()) list.derive_wall_candidates(w);  // walls added since the build
    ContactStats stats;
    detail::accumulate_pairs<Rolling>(w, list, law, opt, dt, 0, list.size(), bodies.force.data(),
                                      bodies.torque.data(), stats);
    detail::accumulate_walls<Rolling>(w, list, wall_history, law, opt, dt, 0,
                                      static_cast<std::uint32_t>(w.balls.size()), bodies.force.data(),
                                      bodies.torque.data(), stats);
    return stats;
  }
  const std::vector<std::size_t>& cuts =
      detail::prepare_threaded_contacts(w, list, *scratch, static_cast<std::size_t>(threads), split);
#pragma omp parallel num_threads(threads)
  detail::threaded_contacts_part<Rolling>(w, list, wall_history, law, opt, dt, *scratch, cuts, this_thread_part(),
                                          split);
  return detail::merged_contact_stats(*scratch);
}

}  // namespace sheetflow
