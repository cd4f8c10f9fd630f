// The whole case as plain, validated structs in SI units. Built by the case reader; nothing downstream reads TOML.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sheetflow/contact/contact_forces.hpp"
#include "sheetflow/contact/laws/hertz_mindlin.hpp"
#include "sheetflow/contact/laws/linear_spring_dashpot.hpp"
#include "sheetflow/coupling/fluid_particle_forces.hpp"
#include "sheetflow/fluid/fluid_column.hpp"
#include "sheetflow/math/vec3.hpp"

namespace sheetflow {

struct DomainSpec {
  double length_x_m = 0.01;  // periodic
  double length_y_m = 0.01;  // periodic
  double height_m = 0.03;    // z from 0 to height
  Vec3 gravity_m_per_s2{0.0, 0.0, -9.81};
  // tan β of the bed (SPEC §5): gravity is turned about y so that it gains a +x (down-slope) component
  // g sin β; the fluid column feels no gravity, so only the grains' buoyant weight turns.
  double bed_slope = 0.0;
};

// The contact law ([contact] law): the paper's linear spring-dashpot, or Hertz-Mindlin.
enum class ContactLawKind { linear_spring_dashpot, hertz_mindlin };

struct MaterialSpec {
  double density_kg_per_m3 = 2650.0;
  ContactLawKind law = ContactLawKind::linear_spring_dashpot;
  LinearSpringDashpotParams contact;  // k_n, k_t, e, mu, gamma_t/gamma_n (e and mu serve both laws)
  HertzMindlinParams hertz;           // E, nu, impact speed; its e and mu are contact's
};

enum class ShapeKind { sphere, composite };
enum class SizeDistribution { single, lognormal, file };
enum class Placement { lattice, random };
enum class Orientation { random, aligned };

// A group of identical-rule mobile bodies.
struct GrainGroupSpec {
  std::size_t count = 0;
  ShapeKind shape = ShapeKind::composite;
  double r2_over_r1 = 0.5;
  double gamma2_rad = 0.0;
  // Volume-equivalent diameter d_n (m): the size of every body, or the median of a log-normal.
  double diameter_m = 1.1e-3;
  // Alternative sizing: the radius of the larger ball (m), R2 = r2_over_r1 * R1 (SPEC §6 grains).
  std::optional<double> r1_m;
  SizeDistribution size_distribution = SizeDistribution::single;
  double geometric_sd = 1.25;    // log-normal geometric standard deviation (> 1)
  double truncate_sigma = 2.0;   // log-normal truncated at +- this many sigma
  std::string sizes_file;        // CSV, one volume-equivalent diameter (m) per row, column `diameter_m`
  std::vector<double> sizes_from_file;  // its contents, read by the case reader; bodies cycle through them
  Placement placement = Placement::lattice;
  double z_min_m = 0.0;          // region the bodies are generated in (CM heights)
  std::optional<double> z_max_m; // default: the domain height
  double jitter = 0.1;           // lattice: random offset as a fraction of the site spacing
  Orientation orientation = Orientation::random;
};

// A layer of fixed balls (rough base) on a square lattice at height z.
struct FixedLayerSpec {
  double ball_diameter_m = 0.0;  // 0: no layer
  double z_m = 0.0;              // centre height
  double spacing_m = 0.0;        // 0: touching (= diameter)
};

// One row of fixed balls across the span (along y) at x = x_m: keeps a tilted bed from sliding as a whole.
struct FixedRowSpec {
  double ball_diameter_m = 0.0;  // 0: no row
  double x_m = 0.0;
  double z_m = 0.0;              // centre height
};

struct FixedBallSpec {
  Vec3 position_m{};
  double radius_m = 0.0;
};

struct WallSpec {
  Vec3 point_m{};
  Vec3 normal{0.0, 0.0, 1.0};
};

struct TimeSpec {
  double duration_s = 0.1;
  std::optional<double> dt_s;     // default: contact duration / steps_per_contact
  double steps_per_contact = 20.0;
  double skin_fraction = 0.2;     // Verlet skin as a fraction of the mean volume-equivalent grain diameter
};

struct OutputSpec {
  double interval_s = 0.01;
  // HDF5 particle snapshots (snapshots.h5): a frame at the first output time at or after each multiple; 0: none.
  double snapshot_interval_s = 0.1;
  std::string directory = "runs/case";
};

// The free stream U∞(t) above the boundary layer; its derivative drives the column (SPEC §4).
enum class FreeStreamKind { none, sine, half_sine_pulse, series, steady };
struct FreeStreamSpec {
  FreeStreamKind kind = FreeStreamKind::none;
  double amplitude_m_per_s = 1.18;   // U (sine and half-sine pulse)
  double period_s = 4.64;            // T; half_sine_pulse: a pulse of T/2 then rest for T/2, every period
  double phase_rad = 0.0;            // sine: U∞ = U sin(2π t/T + phase)
  double pressure_gradient_m_per_s2 = 0.0;  // steady: G = dU∞/dt = −(1/ρ) ∂p/∂x, constant
  std::string series_file;           // series: CSV with columns time_s, velocity_m_per_s
  std::vector<double> series_time_s, series_velocity_m_per_s;  // its contents, read by the case reader
};

struct FluidSpec {
  FluidColumnSettings column;
  CouplingSettings coupling;
  FreeStreamSpec free_stream;
};

// The tilting-bed experiment (SPEC §6): shapes swept, repeats, and the tilt protocol.
struct CriticalAngleSpec {
  std::vector<double> gamma2_rad{0.0};  // each with each r2_over_r1; 0 = sphere
  std::vector<double> r2_over_r1{0.5};
  std::size_t repeats = 10;             // seeds seed, seed + 1, ...
  double settle_s = 1.0;                // settling before the tilt, s
  double step_deg = 0.1;                // fine tilt step
  double hold_s = 1.0;                  // hold at each angle, s
  // Bracketing step; 0 = plain protocol (fine steps from start_deg), the default: bracketing was measured
  // to change the angle (docs/VALIDATION.md §4).
  double coarse_step_deg = 0.0;
  double start_deg = 0.0;               // first angle of the tilt
  double max_deg = 60.0;                // give up above this angle
  double failure_displacement = 0.1;    // mean down-slope displacement during one hold, in grain diameters
  // Plain protocol: also report the angle a stricter criterion (this displacement, grain diameters, at most
  // failure_displacement) would have given: the run's holds up to there are that run's holds exactly. It is
  // also the repose criterion: stepping back, the bed has stopped once a hold moves no more than this.
  // Default: 0.1, or failure_displacement if smaller. Not used by the bracket protocol.
  double slip_displacement = 0.1;
  double repose_step_deg = 0.1;         // step back after failure; 0 = no repose measurement
  // At rest: no grain moved faster than rest_speed (grain diameters per second) over two check intervals.
  double rest_speed = 0.001;
  bool end_hold_at_rest = false;        // end each hold once the bed is at rest (not before min_hold_s)
  double min_hold_s = 0.1;

  // Fine steps from start_deg, no bracketing: the only protocol whose holds before failure do not depend on
  // the failure criterion (so the only one that can report the slip angle too).
  bool plain_protocol() const { return coarse_step_deg == 0.0; }
};

// The sheet-flow experiment (SPEC §7): settle in still water, then wave periods, the first discarded.
struct SheetFlowSpec {
  double settle_s = 0.5;                // still water before the wave starts, s
  std::size_t periods = 5;              // wave periods run after settling
  std::size_t discarded_periods = 1;    // not scored (spin-up)
  std::size_t profile_phases = 8;       // profiles written at this many phases of every scored period
  double bin_m = 0.25e-3;               // height bins of the bed measures (volume slices), m
  double sheet_concentration = 0.08;    // upper edge of the sheet layer: c falls below this
  double bed_concentration = 0.3;       // bed surface: c falls below this
  double moving_fraction = 0.05;        // lower edge: grains move faster than this fraction of |U∞|
};

struct CaseSpec {
  std::string title = "untitled case";
  std::uint64_t seed = 1;
  DomainSpec domain;
  MaterialSpec material;
  ContactOptions contact;
  std::vector<WallSpec> walls;
  FixedLayerSpec fixed_layer;
  FixedRowSpec fixed_row;
  std::vector<FixedBallSpec> fixed_balls;
  std::vector<GrainGroupSpec> grains;
  std::string initial_state_file;  // final_state.csv of an earlier run; replaces grains and fixed balls
  TimeSpec time;
  OutputSpec output;
  std::optional<CriticalAngleSpec> critical_angle;
  std::optional<FluidSpec> fluid;
  std::optional<SheetFlowSpec> sheet_flow;
};

}  // namespace sheetflow
