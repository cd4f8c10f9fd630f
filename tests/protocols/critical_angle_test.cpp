// The tilting-bed protocol on a reduced bed (SPEC §6): what it must show with coarse steps in CI time.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sheetflow/io/binary_stream.hpp"
#include "sheetflow/io/case_reader.hpp"
#include "sheetflow/io/checkpoint.hpp"
#include "sheetflow/protocols/critical_angle.hpp"
#include "sheetflow/protocols/timed_run.hpp"
#include "sheetflow/scene/scene_builder.hpp"

namespace sheetflow {
namespace {

// 100 grains of R1 = 2.5 mm in a 50 x 20 mm periodic footprint, held by one fixed row; coarse protocol.
std::string reduced_case(double friction, const std::string& gamma2_list, int repeats) {
  return R"(
seed = 11
[domain]
length_x_m = 0.05
length_y_m = 0.02
height_m = 0.1
[material]
normal_stiffness_N_per_m = 9000.0
restitution = 0.8
friction = )" + std::to_string(friction) +
         R"(
[fixed_row]
ball_diameter_m = 0.005
[[grains]]
count = 100
r1_m = 0.0025
placement = "random"
z_min_m = 0.0055
[critical_angle]
gamma2 = )" + gamma2_list +
         R"(
repeats = )" + std::to_string(repeats) +
         R"(
settle_s = 0.5
step_deg = 1.0
hold_s = 0.25
coarse_step_deg = 4.0
max_deg = 45.0
failure_displacement = 0.1
repose_step_deg = 0.0
)";
}

CaseSpec parse(const std::string& text) { return read_case_text(text, "<reduced critical-angle case>"); }

TEST(CriticalAngle, AFrictionlessBedFailsBelowAFrictionalOne) {
  // Without friction only the fixed row and the packing's interlocking hold the bed; with mu = 0.5 the same
  // seeds must stand steeper on average. One 100-sphere bed is chaotic (round-off-level changes to the engine
  // moved one seed's failure between 0 and 14 degrees frictionless and 13 to 19 with friction), so the test
  // compares the means of three seeds and asserts no absolute bound.
  const auto mean_angle = [](double friction) {
    const CaseSpec spec = parse(reduced_case(friction, R"(["0"])", 3));
    double sum = 0.0;
    for (const auto& job : critical_angle_jobs(spec)) {
      const CriticalAngleOutcome out = run_critical_angle_job(spec, job);
      // 45: max_deg, the bed never failed; 0: the start angle, for a bed that was not even stable there (the
      // protocol then reports no critical angle, NaN: a frictionless bed may still creep when the tilt begins).
      const double critical = std::isnan(out.tilt.critical_deg) ? 0.0 : out.tilt.critical_deg;
      sum += out.tilt.failed ? critical : 45.0;
    }
    return sum / 3.0;
  };
  const double frictionless = mean_angle(0.0), frictional = mean_angle(0.5);
  std::printf("[ measured ] spheres, mean of 3 seeds: critical angle %.1f deg frictionless, %.1f deg with mu = 0.5\n",
              frictionless, frictional);
  EXPECT_LT(frictionless, frictional);
}

TEST(CriticalAngle, CompositesStandSteeperThanSpheresForTheSameSeeds) {
  const CaseSpec spec = parse(reduced_case(0.5, R"(["0", "0.625pi"])", 2));
  double sphere = 0.0, composite = 0.0;
  for (const auto& job : critical_angle_jobs(spec)) {
    const CriticalAngleOutcome out = run_critical_angle_job(spec, job);
    ASSERT_TRUE(out.tilt.failed) << job.name();
    std::printf("[ measured ] %s: critical angle %.1f deg\n", job.name().c_str(), out.tilt.critical_deg);
    (job.gamma2_rad == 0.0 ? sphere : composite) += out.tilt.critical_deg / 2.0;
  }
  EXPECT_GT(composite, sphere + 3.0);
}

TEST(CriticalAngle, ATiltStoppedAfterEveryHoldAndRestoredFromItsCheckpointEndsAsOneUninterruptedRun) {
  const CaseSpec spec = parse(reduced_case(0.5, R"(["0.625pi"])", 1));
  const CriticalAngleJob job = critical_angle_jobs(spec).at(0);
  const CriticalAngleOutcome whole = run_critical_angle_job(spec, job);
  ASSERT_TRUE(whole.tilt.failed);

  // The same job by hand: settle, then one hold per call, each call starting from fresh Simulations
  // restored from the bytes the previous one saved (the bed, and while bracketing the stable state).
  const CaseSpec c = case_for_job(spec, job);
  auto fresh = [&]() {
    auto s = make_simulation(c, build_world(c));
    set_tilt(s->world(), 9.81, 0.0);
    s->refresh_forces();
    return s;
  };
  auto sim = fresh();
  run_for_duration(*sim, c.critical_angle->settle_s, c.critical_angle->settle_s, {}, nullptr);
  const TiltProtocol protocol(tilt_settings(*c.critical_angle, whole.d_n_m), 9.81);
  std::string saved_bed, saved_stable, saved_progress;
  TiltControl control;
  control.stop_requested = []() { return true; };
  control.encode = [&](const TiltProgress& p, const Simulation* stable) {
    BinaryOut o;
    o.put(p.encode());
    o.put(checkpoint_bytes(*sim, ""));
    o.put(stable ? checkpoint_bytes(*stable, "") : std::string());
    return o.bytes();
  };
  control.save = [&](const std::string& bytes) {
    BinaryIn in(bytes, "saved tilt");
    in.get(saved_progress), in.get(saved_bed), in.get(saved_stable);
  };
  TiltResult split;
  bool finished = protocol.run(*sim, split, {}, control);
  int calls = 1;
  while (!finished) {
    sim = fresh();
    restore_checkpoint_bytes(saved_bed, "bed", *sim);
    const TiltProgress progress = TiltProgress::decode(saved_progress);
    std::unique_ptr<Simulation> stable;
    if (!saved_stable.empty()) {
      stable = fresh();
      restore_checkpoint_bytes(saved_stable, "stable", *stable);
    }
    control.resume = &progress;
    control.resume_stable = stable.get();
    finished = protocol.run(*sim, split, {}, control);
    ++calls;
  }
  EXPECT_EQ(static_cast<std::size_t>(calls), whole.tilt.holds.size()) << "one hold per call";
  EXPECT_EQ(split.critical_deg, whole.tilt.critical_deg);
  EXPECT_TRUE(split.repose_deg == whole.tilt.repose_deg ||
              (std::isnan(split.repose_deg) && std::isnan(whole.tilt.repose_deg)));
  ASSERT_EQ(split.holds.size(), whole.tilt.holds.size());
  for (std::size_t k = 0; k < split.holds.size(); ++k) {
    EXPECT_EQ(split.holds[k].angle_deg, whole.tilt.holds[k].angle_deg) << k;
    EXPECT_EQ(split.holds[k].mean_displacement_m, whole.tilt.holds[k].mean_displacement_m) << "bit for bit, hold " << k;
  }
}

// Why one run can report two criteria: until its first hold above a threshold, a plain run's holds do not
// depend on the threshold, so a run with a loose criterion (1 d_n) read at a strict one (0.1 d_n) must give
// the strict run's critical angle exactly, and cannot stand less steep by its own.
TEST(CriticalAngle, ARunWithALooseCriterionGivesTheStrictCriterionsAngleExactly) {
  const auto plain = [](double failure) {
    std::string text = reduced_case(0.5, R"(["0.625pi"])", 1);
    text.replace(text.find("coarse_step_deg = 4.0"), 21, "coarse_step_deg = 0.0");
    text.replace(text.find("failure_displacement = 0.1"), 26, "failure_displacement = " + std::to_string(failure));
    text.replace(text.find("max_deg = 45.0"), 14, "start_deg = 15.0\nmax_deg = 45.0");  // CI time
    text.replace(text.find("repose_step_deg = 0.0"), 21, "repose_step_deg = 1.0");
    const CaseSpec spec = parse(text);
    return run_critical_angle_job(spec, critical_angle_jobs(spec).at(0));
  };
  const CriticalAngleOutcome strict = plain(0.1), loose = plain(1.0);
  ASSERT_TRUE(strict.tilt.failed);
  ASSERT_TRUE(loose.tilt.failed);
  ASSERT_FALSE(std::isnan(strict.tilt.critical_deg)) << "the bed held at the first angle";
  std::printf("[ measured ] beach-sand composites, 1 deg steps: critical angle %.1f deg at 0.1 d_n, %.1f deg at 1 d_n; "
              "the 1 d_n run read at 0.1 d_n: %.1f deg\n",
              strict.tilt.critical_deg, loose.tilt.critical_deg, loose.slip_deg);
  EXPECT_EQ(loose.slip_deg, strict.tilt.critical_deg);
  EXPECT_EQ(strict.slip_deg, strict.tilt.critical_deg) << "at its own threshold a run reads its own angle";
  EXPECT_GE(loose.tilt.critical_deg, strict.tilt.critical_deg);
  // The two runs are one run up to the strict one's failure, hold for hold.
  std::size_t shared = 0;
  while (shared < strict.tilt.holds.size() && strict.tilt.holds[shared].phase == HoldRecord::Phase::refine) ++shared;
  ASSERT_LE(shared, loose.tilt.holds.size());
  for (std::size_t k = 0; k < shared; ++k)
    EXPECT_EQ(loose.tilt.holds[k].mean_displacement_m, strict.tilt.holds[k].mean_displacement_m) << "hold " << k;
  // Stepping back, the loose run's bed has stopped only once a hold moves no more than 0.1 d_n.
  const double slip_m = 0.1 * loose.d_n_m;
  ASSERT_FALSE(std::isnan(loose.tilt.repose_deg));
  int repose_holds = 0;
  for (const HoldRecord& h : loose.tilt.holds) {
    if (h.phase != HoldRecord::Phase::repose) continue;
    ++repose_holds;
    const bool last = h.angle_deg == loose.tilt.repose_deg;
    EXPECT_EQ(h.mean_displacement_m <= slip_m, last) << "repose hold at " << h.angle_deg << " deg";
    EXPECT_EQ(h.moved, !last);
  }
  std::printf("[ measured ] the 1 d_n run stopped at %.1f deg after %d holds back\n", loose.tilt.repose_deg, repose_holds);
}

TEST(CriticalAngle, TheStrictCriterionsAngleIsTheLastAngleBeforeTheFirstHoldAboveIt) {
  TiltSettings s;
  s.step_deg = 0.5;
  s.start_deg = 2.0;
  TiltResult r;
  const auto hold = [&](HoldRecord::Phase phase, double angle, double moved_m) {
    HoldRecord h;
    h.phase = phase;
    h.angle_deg = angle;
    h.mean_displacement_m = moved_m;
    r.holds.push_back(h);
  };
  hold(HoldRecord::Phase::refine, 2.0, 1e-6);
  hold(HoldRecord::Phase::refine, 2.5, 3e-4);
  hold(HoldRecord::Phase::refine, 3.0, 2e-3);
  hold(HoldRecord::Phase::repose, 2.5, 5e-4);
  EXPECT_EQ(critical_deg_at_threshold(r, s, 1e-3), 2.5);
  EXPECT_EQ(critical_deg_at_threshold(r, s, 1e-4), 2.0);
  EXPECT_EQ(critical_deg_at_threshold(r, s, 3e-4), 2.5) << "above, not at, the threshold";
  EXPECT_TRUE(std::isnan(critical_deg_at_threshold(r, s, 1e-7))) << "the first hold already moved";
  EXPECT_TRUE(std::isnan(critical_deg_at_threshold(r, s, 1e-2))) << "no hold moved that far";
}

TEST(Tilt, GravityTurnsAboutYWithTheDownSlopeTowardsPlusX) {
  World w;
  set_tilt(w, 9.81, 30.0);
  EXPECT_NEAR(w.gravity.x, 9.81 * 0.5, 1e-12);
  EXPECT_EQ(w.gravity.y, 0.0);
  EXPECT_NEAR(w.gravity.z, -9.81 * std::sqrt(3.0) / 2.0, 1e-12);
}

}  // namespace
}  // namespace sheetflow
