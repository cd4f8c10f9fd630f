// Checkpoint restore refuses what passes the checksum but cannot be run: a checkpoint of a case with another
// box, and files made to pass the CRC whose indices point outside their own bodies and balls or whose state
// is not finite (found by fuzz/checkpoint_fuzzer.cpp: the next step read past the body arrays, or converted
// a NaN position to a cell index).
#include "sheetflow/io/checkpoint.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "../testing/scene.hpp"
#include "sheetflow/parallel/body_split.hpp"
#include "sheetflow/world/world_builder.hpp"

namespace sheetflow {
namespace {

// Two beach-sand composites (balls 0, 1 of body 0 and 2, 3 of body 1) over a floor, in a box `side` high,
// dry or under a 10-slab wave.
Simulation two_composites(double side = 0.01, bool wave = false) {
  World w = testing::empty_world({0.0, 0.0, 0.0}, {0.01, 0.01, side}, {0.0, 0.0, -9.81});
  w.walls.push_back(Wall{{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}});
  for (const double x : {0.003, 0.007}) {
    BodyInit init;
    init.position = {x, 0.005, 0.002};
    add_body(w, testing::beach_sand(0.5e-3), 2650.0, init);
  }
  LinearSpringDashpotParams p;
  p.normal_stiffness = 8000.0;
  std::optional<FluidCoupling> fluid;
  if (wave) {
    FluidColumnSettings column;
    column.slabs = 10;
    fluid.emplace(FluidColumn(column), FreeStream::sine(0.5, 2.0), CouplingSettings{});
  }
  return Simulation(std::move(w), ContactLaw{LinearSpringDashpot{p}}, EngineOptions{1.0e-6, 1.0e-4, {}},
                    std::move(fluid));
}

// The checkpoint with its payload edited and its length and checksum made to match again, as a file crafted (or
// written by a faulty program) would be.
std::string with_payload(const std::string& checkpoint, const std::function<void(std::string&)>& edit) {
  const std::size_t header = 8 + std::strlen("sheetflow-checkpoint") + 4 + 8 + std::strlen(SHEETFLOW_VERSION) + 8 + 4;
  std::string payload = checkpoint.substr(header);
  edit(payload);
  const auto crc = static_cast<std::uint32_t>(
      crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(payload.data()), static_cast<uInt>(payload.size())));
  std::string out = checkpoint.substr(0, header) + payload;
  const auto length = static_cast<std::uint64_t>(payload.size());
  std::memcpy(out.data() + header - 12, &length, 8);
  std::memcpy(out.data() + header - 4, &crc, 4);
  return out;
}

// The checkpoint with the one place `from` is in its payload replaced by `to`.
std::string with_payload_edit(const std::string& checkpoint, const std::string& from, const std::string& to) {
  return with_payload(checkpoint, [&](std::string& payload) {
    const std::size_t at = payload.find(from);
    ASSERT_NE(at, std::string::npos) << "pattern not in the payload";
    EXPECT_EQ(payload.find(from, at + 1), std::string::npos) << "pattern not unique in the payload";
    payload.replace(at, from.size(), to);
  });
}

// Values as BinaryOut writes them: a vector is its 64-bit length, then the values.
template <class T>
std::string bytes_of(const T& v) {
  return std::string(reinterpret_cast<const char*>(&v), sizeof v);
}
std::string vector_bytes(std::initializer_list<std::uint32_t> v) {
  std::string s = bytes_of(std::uint64_t{v.size()});
  for (const std::uint32_t x : v) s += bytes_of(x);
  return s;
}

// A format-4 checkpoint of a one-thread run without fluid, as format 3 wrote it: without the pair cut (its two
// empty vectors before the forcing start and the protocol string, which end the payload).
std::string without_pair_cut(const std::string& checkpoint, const std::string& protocol) {
  return with_payload(checkpoint, [&](std::string& payload) {
    const std::size_t tail = 8 + 8 + protocol.size(), cut = 16;
    ASSERT_GE(payload.size(), tail + cut);
    ASSERT_EQ(payload.substr(payload.size() - tail - cut, cut), std::string(cut, '\0')) << "an empty cut";
    payload.erase(payload.size() - tail - cut, cut);
  });
}

std::string restore_error(const std::string& bytes, bool wave = false) {
  Simulation sim = two_composites(0.01, wave);
  try {
    restore_checkpoint_bytes(bytes, "checkpoint.bin", sim);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(Checkpoint, AnIntactCheckpointRestoresDryAndUnderAWave) {
  for (const bool wave : {false, true}) {
    const Simulation sim = two_composites(0.01, wave);
    EXPECT_EQ(restore_error(checkpoint_bytes(sim, "protocol"), wave), "") << (wave ? "wave" : "dry");
  }
}

TEST(Checkpoint, ACheckpointWhoseBallBelongsToNoBodyIsRefused) {
  const Simulation sim = two_composites();
  ASSERT_EQ(sim.world().balls.body, (std::vector<std::uint32_t>{0, 0, 1, 1}));
  const std::string m = restore_error(
      with_payload_edit(checkpoint_bytes(sim, ""), vector_bytes({0, 0, 1, 1}), vector_bytes({0, 0, 1, 7})));
  EXPECT_NE(m.find("checkpoint.bin: holds indices outside its own bodies and balls"), std::string::npos) << m;
  EXPECT_NE(m.find("remove it or run with --overwrite"), std::string::npos) << m;
}

TEST(Checkpoint, ACheckpointWhoseBodyHasBallsPastTheLastIsRefused) {
  const Simulation sim = two_composites();
  ASSERT_EQ(sim.world().bodies.first_ball, (std::vector<std::uint32_t>{0, 2}));
  const std::string m =
      restore_error(with_payload_edit(checkpoint_bytes(sim, ""), vector_bytes({0, 2}), vector_bytes({0, 3})));
  EXPECT_NE(m.find("holds indices outside its own bodies and balls"), std::string::npos) << m;
}

TEST(Checkpoint, ACheckpointWhoseBodyHasNoShapeRecordIsRefused) {
  const Simulation sim = two_composites();
  ASSERT_EQ(sim.world().bodies.shape, (std::vector<std::uint32_t>{0, 1}));
  const std::string m =
      restore_error(with_payload_edit(checkpoint_bytes(sim, ""), vector_bytes({0, 1}), vector_bytes({0, 2})));
  EXPECT_NE(m.find("holds indices outside its own bodies and balls"), std::string::npos) << m;
}

TEST(Checkpoint, ACheckpointOfACaseWithAnotherBoxIsRefused) {
  const Simulation taller = two_composites(0.02);
  const std::string m = restore_error(checkpoint_bytes(taller, ""));
  EXPECT_NE(m.find("checkpoint.bin: was written for another box"), std::string::npos) << m;
}

TEST(Checkpoint, ACheckpointHoldingANaNPositionIsRefused) {
  const Simulation sim = two_composites();
  const Vec3 at = sim.world().bodies.position[1];
  const Vec3 nan_x{std::nan(""), at.y, at.z};
  const std::string m = restore_error(with_payload_edit(checkpoint_bytes(sim, ""), bytes_of(at), bytes_of(nan_x)));
  EXPECT_NE(m.find("holds a non-finite state of body 1"), std::string::npos) << m;
}

TEST(Checkpoint, ACheckpointWhoseWaveStartsAtNaNIsRefusedAsAReaderError) {
  const Simulation sim = two_composites(0.01, true);
  // The payload ends with the forcing start (s), then the protocol blob (its length, here 0).
  const std::string m = restore_error(with_payload(checkpoint_bytes(sim, ""),
                                                   [](std::string& payload) {
                                                     const double nan = std::nan("");
                                                     payload.replace(payload.size() - 16, 8, bytes_of(nan));
                                                   }),
                                      true);
  EXPECT_NE(m.find("checkpoint.bin: holds a non-finite forcing start time"), std::string::npos) << m;
}


// Format 2 held every body's angular momentum in its body frame; a grain (I1 = I2: a sphere, a composite) now
// carries its own in the world frame (Bodies). A format-2 checkpoint's grains spin on as they spun.
TEST(Checkpoint, AFormat2CheckpointsGrainsSpinOnAsTheySpun) {
  const auto spinning = [] {
    World w = testing::empty_world({0.0, 0.0, 0.0}, {0.01, 0.01, 0.01}, {0.0, 0.0, -9.81});
    BodyInit init;
    init.orientation = normalized(Quat{0.6, -0.3, 0.5, 0.2});
    init.angular_velocity = {40.0, -25.0, 60.0};
    init.position = {0.003, 0.005, 0.005};
    add_body(w, CompositeShape::sphere(0.5e-3), 2650.0, init);
    init.position = {0.007, 0.005, 0.005};
    add_body(w, testing::beach_sand(0.5e-3), 2650.0, init);
    LinearSpringDashpotParams p;
    p.normal_stiffness = 8000.0;
    return Simulation(std::move(w), ContactLaw{LinearSpringDashpot{p}}, EngineOptions{1.0e-6, 1.0e-4, {}});
  };
  const Simulation saved = spinning();
  const Bodies& b = saved.world().bodies;
  // As format 2 wrote it: each grain's angular momentum in its body frame, the format field 2.
  std::string v2 = without_pair_cut(checkpoint_bytes(saved, "protocol"), "protocol");
  for (std::size_t i = 0; i < 2; ++i) {
    ASSERT_TRUE(b.axisymmetric(i));
    const Vec3 l_body = b.body_frame_angular_momentum(i);
    ASSERT_GT(norm(b.angular_momentum[i] - l_body), 1e-3 * norm(l_body)) << "the orientation is not trivial";
    v2 = with_payload_edit(v2, bytes_of(b.angular_momentum[i]), bytes_of(l_body));
  }
  const std::uint32_t format2 = 2;
  std::memcpy(v2.data() + 8 + std::strlen("sheetflow-checkpoint"), &format2, 4);
  Simulation restored = spinning();
  restored.run_steps(3);  // another state, so that the restore has something to overwrite
  restore_checkpoint_bytes(v2, "checkpoint.bin", restored);
  for (std::size_t i = 0; i < 2; ++i) {
    const Bodies& r = restored.world().bodies;
    EXPECT_LT(norm(r.angular_momentum[i] - b.angular_momentum[i]), 1e-15 * norm(b.angular_momentum[i])) << i;
    EXPECT_EQ(r.angular_velocity[i], b.angular_velocity[i]) << i;
  }
  // The same bytes as format 3 are read as they stand: the body-frame L taken for the world's.
  std::memcpy(v2.data() + 8 + std::strlen("sheetflow-checkpoint"), "\3\0\0\0", 4);
  restore_checkpoint_bytes(v2, "checkpoint.bin", restored);
  EXPECT_EQ(restored.world().bodies.angular_momentum[0], b.body_frame_angular_momentum(0));
}

// 50 columns of two spheres on a floor, 3 r apart in a periodic row, on two threads whose pair list is cut again
// every 50 steps. The upper sphere of the first 25 columns starts 0.1 r above its lower one and rests on it
// after ≈ 1 900 steps; those of the others start 0.4 r above and are still falling then (they land at ≈ 2 550). A 0.5 r skin lists
// each column's pair and needs no rebuild: the cut of the build (no pair touching) stays, the recuts follow the
// landings.
Simulation columns_on_two_threads() {
  constexpr double r = 0.5e-3;
  World w = testing::empty_world({0.0, 0.0, 0.0}, {150.0 * r, 8.0 * r, 20.0 * r}, {0.0, 0.0, -9.81});
  w.walls.push_back(Wall{{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}});
  for (int k = 0; k < 50; ++k)
    for (const double z : {r, (k < 25 ? 3.1 : 3.4) * r}) {
      BodyInit init;
      init.position = {(3.0 * k + 1.5) * r, 4.0 * r, z};
      add_body(w, CompositeShape::sphere(r), 2650.0, init);
    }
  LinearSpringDashpotParams p;
  p.normal_stiffness = 8000.0;
  p.restitution = 0.05;  // the landings stick
  EngineOptions o{2.0e-6, 0.5 * r, {}};
  o.threads = 2;
  o.recut_pairs_every_steps = 50;
  return Simulation(std::move(w), ContactLaw{LinearSpringDashpot{p}}, o);
}

// The threads' cut of the pairs in effect, and the cut the last build's contacts would give.
std::vector<std::size_t> cut_in_effect(const Simulation& sim, bool as_built) {
  NeighbourList list = sim.neighbours();
  BodySplit split;
  split.plan(sim.world().bodies, 2);
  if (as_built) list.forget_cuts();
  return list.balanced_cuts(sim.world(), 2, &split);
}

// Two threads cut the pairs again at fixed steps from the contacts of the moment, and the cut sets the order of
// their force sums: a run resumed from a checkpoint taken after a recut, before the next one and before the next
// rebuild, continues bit for bit.
TEST(Checkpoint, ATwoThreadRunResumedBetweenRecutsOfItsPairsContinuesBitForBit) {
  Simulation whole = columns_on_two_threads();
  ASSERT_EQ(whole.neighbours().size(), 50u) << "one pair a column";
  whole.run_steps(2020);
  ASSERT_EQ(whole.neighbours().rebuild_count(), 1u) << "only the first build";
  ASSERT_EQ(whole.contact_stats().contacts, 50u + 25u) << "every column on the floor, the first 25 landed";
  ASSERT_NE(cut_in_effect(whole, false), cut_in_effect(whole, true))
      << "the recut at step 2000 differs from the cut of the build";
  const std::string bytes = checkpoint_bytes(whole, "");
  Simulation resumed = columns_on_two_threads();
  resumed.run_steps(7);  // another state for the restore to overwrite
  restore_checkpoint_bytes(bytes, "checkpoint.bin", resumed);
  EXPECT_EQ(cut_in_effect(resumed, false), cut_in_effect(whole, false));
  whole.run_steps(25);
  resumed.run_steps(25);
  const Bodies &a = whole.world().bodies, &b = resumed.world().bodies;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.position[i], b.position[i]) << "body " << i;
    EXPECT_EQ(a.velocity[i], b.velocity[i]) << "body " << i;
    EXPECT_EQ(a.force[i], b.force[i]) << "body " << i;
  }
}

TEST(Checkpoint, ACheckpointWhosePairCutGoesBackIsRefused) {
  Simulation sim = columns_on_two_threads();
  sim.run_steps(60);
  const std::vector<std::size_t> cut = cut_in_effect(sim, false);
  ASSERT_EQ(cut.size(), 3u);
  std::string saved, crossed;
  for (const std::size_t c : cut) saved += bytes_of(std::uint64_t{c});
  for (const std::size_t c : {cut[0], cut[2] + 1, cut[2]}) crossed += bytes_of(std::uint64_t{c});
  const std::string bad = with_payload_edit(checkpoint_bytes(sim, ""), bytes_of(std::uint64_t{3}) + saved,
                                            bytes_of(std::uint64_t{3}) + crossed);
  Simulation other = columns_on_two_threads();
  try {
    restore_checkpoint_bytes(bad, "checkpoint.bin", other);
    ADD_FAILURE() << "a cut past the list's end and going back was restored";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cut of the pair list"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sheetflow
