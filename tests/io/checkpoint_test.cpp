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

#include "../testing/scene.hpp"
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

// The checkpoint with its payload edited and the checksum made to match again, as a file crafted (or
// written by a faulty program) would be.
std::string with_payload(const std::string& checkpoint, const std::function<void(std::string&)>& edit) {
  const std::size_t header = 8 + std::strlen("sheetflow-checkpoint") + 4 + 8 + std::strlen(SHEETFLOW_VERSION) + 8 + 4;
  std::string payload = checkpoint.substr(header);
  edit(payload);
  const auto crc = static_cast<std::uint32_t>(
      crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(payload.data()), static_cast<uInt>(payload.size())));
  std::string out = checkpoint.substr(0, header) + payload;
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

// Two spheres over a floor, dry.
Simulation two_spheres() {
  World w = testing::empty_world({0.0, 0.0, 0.0}, {0.01, 0.01, 0.01}, {0.0, 0.0, -9.81});
  w.walls.push_back(Wall{{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}});
  for (const double x : {0.004, 0.0049}) {
    BodyInit init;
    init.position = {x, 0.005, 0.00049};  // m: overlapping each other and the floor
    add_body(w, CompositeShape::sphere(0.5e-3), 2650.0, init);
  }
  LinearSpringDashpotParams p;
  p.normal_stiffness = 8000.0;
  return Simulation(std::move(w), ContactLaw{LinearSpringDashpot{p}}, EngineOptions{1.0e-6, 1.0e-4, {}}, {});
}

TEST(Checkpoint, ARestoredBedOfSpheresKeepsTheCentredGatherAndStepsOnAlike) {
  Simulation run = two_spheres();
  run.run_steps(10);
  ASSERT_TRUE(run.neighbours().centred_balls());
  Simulation restored = two_spheres();
  restore_checkpoint_bytes(checkpoint_bytes(run, "protocol"), "checkpoint.bin", restored);
  EXPECT_TRUE(restored.neighbours().centred_balls()) << "noted from the restored list's balls";
  const auto rebuilds = restored.neighbours().rebuild_count();
  run.run_steps(5);
  restored.run_steps(5);
  EXPECT_EQ(restored.neighbours().rebuild_count(), rebuilds) << "the five steps used the restored list";
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(run.world().bodies.position[i], restored.world().bodies.position[i]) << "body " << i;
    EXPECT_EQ(run.world().bodies.angular_momentum[i], restored.world().bodies.angular_momentum[i]) << "body " << i;
  }
  EXPECT_GT(run.contact_stats().contacts, 1u) << "the spheres touch each other and the floor";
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
  std::string v2 = checkpoint_bytes(saved, "protocol");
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

}  // namespace
}  // namespace sheetflow
