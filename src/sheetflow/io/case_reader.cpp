// The one place that reads case-file TOML (DESIGN.md): keys, types, ranges and defaults of a dry case.
#include "sheetflow/io/case_reader.hpp"

#include "sheetflow/io/csv_columns.hpp"
#include "sheetflow/io/sizes_csv.hpp"
#include "sheetflow/shape/composite_shape.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

namespace sheetflow {

namespace {

// An optional whole number in [lo, hi] (a count), or `fallback` when the key is absent.
std::size_t count_in(TomlTableReader& t, const std::string& key, std::int64_t lo, std::int64_t hi, std::size_t fallback) {
  const auto n = t.integer(key);
  if (!n) return fallback;
  t.require(*n >= lo && *n <= hi, key, "must be between " + std::to_string(lo) + " and " + std::to_string(hi));
  return static_cast<std::size_t>(*n);
}

// Absolute, so that the resolved case names the same file from any working directory (and reads back equal).
std::string resolve_path(const std::string& p, const std::string& base_dir) {
  if (p.empty()) return p;
  const std::filesystem::path path(p);
  if (path.is_absolute()) return p;
  return std::filesystem::absolute(std::filesystem::path(base_dir) / path).lexically_normal().string();
}

void read_domain(TomlTableReader& t, DomainSpec& d) {
  d.length_x_m = t.number("length_x_m", d.length_x_m);
  d.length_y_m = t.number("length_y_m", d.length_y_m);
  d.height_m = t.number("height_m", d.height_m);
  d.gravity_m_per_s2 = t.vec3("gravity_m_per_s2").value_or(d.gravity_m_per_s2);
  d.bed_slope = t.number("bed_slope", d.bed_slope);
  t.require(d.length_x_m > 0.0, "length_x_m", "must be positive (m)");
  t.require(d.length_y_m > 0.0, "length_y_m", "must be positive (m)");
  t.require(d.height_m > 0.0, "height_m", "must be positive (m)");
  t.require(is_finite(d.gravity_m_per_s2), "gravity_m_per_s2", "must be finite (m/s^2)");
  t.require(std::abs(d.bed_slope) <= 1.0, "bed_slope", "must be tan(beta) in [-1, 1] (King's tunnel: -0.096 to 0.16)");
  t.require(d.bed_slope == 0.0 || (d.gravity_m_per_s2.x == 0.0 && d.gravity_m_per_s2.y == 0.0), "bed_slope",
            "needs a vertical gravity_m_per_s2 (the slope turns it); give one or the other");
  t.finish();
}

void read_material(TomlTableReader& t, MaterialSpec& m) {
  auto& c = m.contact;
  const bool hertz = m.law == ContactLawKind::hertz_mindlin;
  m.density_kg_per_m3 = t.number("density_kg_per_m3", m.density_kg_per_m3);
  if (hertz) {
    const char* why = "applies to contact.law = \"linear_spring_dashpot\"; the Hertz law's stiffness comes from "
                      "youngs_modulus_Pa and poisson_ratio";
    for (const char* k : {"normal_stiffness_N_per_m", "tangential_stiffness_N_per_m", "tangential_damping_ratio"})
      t.forbid(k, why);
    t.forbid("rolling_friction", "is not available with contact.law = \"hertz_mindlin\" (rolling resistance is a "
                                 "sensitivity of the linear law); remove it or use the linear law");
    auto& h = m.hertz;
    h.youngs_modulus = t.number("youngs_modulus_Pa", h.youngs_modulus);
    h.poisson_ratio = t.number("poisson_ratio", h.poisson_ratio);
    h.impact_speed = t.number("impact_speed_m_per_s", h.impact_speed);
    t.require(h.youngs_modulus > 0.0, "youngs_modulus_Pa",
              "must be positive (Pa; quartz 7e10, DEM runs often 1e7-1e9)");
    t.require(h.poisson_ratio >= 0.0 && h.poisson_ratio < 0.5, "poisson_ratio", "must be in [0, 0.5)");
    t.require(h.impact_speed > 0.0 && h.impact_speed <= 100.0, "impact_speed_m_per_s",
              "must be in (0, 100] m/s: the fastest normal impact the time step must resolve");
    c.restitution = t.number("restitution", c.restitution);
    t.require(c.restitution > 0.1 && c.restitution <= 1.0, "restitution", "must be in (0.1, 1] for the Hertz law");
  } else {
    const char* why = "applies to contact.law = \"hertz_mindlin\"; set it there, or remove it";
    for (const char* k : {"youngs_modulus_Pa", "poisson_ratio", "impact_speed_m_per_s"}) t.forbid(k, why);
    c.normal_stiffness = t.number("normal_stiffness_N_per_m", c.normal_stiffness);
    c.tangential_stiffness =
        t.number("tangential_stiffness_N_per_m", kDefaultTangentialToNormalStiffness * c.normal_stiffness);
    c.tangential_damping_ratio = t.number("tangential_damping_ratio", c.tangential_damping_ratio);
    c.rolling_friction = t.number("rolling_friction", c.rolling_friction);
    c.restitution = t.number("restitution", c.restitution);
    t.require(c.normal_stiffness > 0.0, "normal_stiffness_N_per_m", "must be positive (N/m)");
    t.require(c.tangential_stiffness > 0.0, "tangential_stiffness_N_per_m",
              "must be positive (N/m; default 2/7 of normal)");
    // At e <= exp(-2) = 0.135 the repulsive contact is overdamped and has no contact duration (time_step.hpp).
    t.require(c.restitution > std::exp(-2.0) && c.restitution <= 1.0, "restitution",
              "must be in (0.135, 1]: at or below exp(-2) = 0.135 the normal contact is overdamped and has no contact "
              "duration to derive the time step from");
    t.require(c.tangential_damping_ratio >= 0.0, "tangential_damping_ratio", "must be >= 0");
    t.require(c.rolling_friction >= 0.0 && c.rolling_friction <= 1.0, "rolling_friction",
              "must be in [0, 1] (the rolling moment's cap over R* F_n; 0, the default, is no rolling resistance)");
  }
  c.friction = t.number("friction", c.friction);
  t.require(m.density_kg_per_m3 > 0.0, "density_kg_per_m3", "must be positive (kg/m^3; quartz is 2650)");
  t.require(c.friction >= 0.0 && c.friction <= 10.0, "friction", "must be in [0, 10]");
  t.finish();
}

void read_grains(TomlTableReader& t, GrainGroupSpec& g, const DomainSpec& d, const std::string& base_dir) {
  const auto count = t.integer("count");
  t.require(count.has_value(), "count", "missing: how many bodies this group has");
  t.require(*count > 0 && *count <= 10'000'000, "count", "must be between 1 and 10^7");
  g.count = static_cast<std::size_t>(*count);
  const auto shape = t.choice("shape", {"sphere", "composite"}).value_or("composite");
  g.shape = shape == "sphere" ? ShapeKind::sphere : ShapeKind::composite;
  if (g.shape == ShapeKind::composite) {
    g.r2_over_r1 = t.number("r2_over_r1", g.r2_over_r1);
    g.gamma2_rad = t.angle("gamma2").value_or(0.625 * std::numbers::pi);
    t.require(g.r2_over_r1 > 0.0 && g.r2_over_r1 <= 1.0, "r2_over_r1", "must be in (0, 1] (R2 <= R1)");
    t.require(g.gamma2_rad >= 0.0 && g.gamma2_rad <= std::numbers::pi + 1e-12, "gamma2",
              "must be in [0, pi] (radians, or a string like \"0.625pi\")");
  } else {
    for (const char* k : {"r2_over_r1", "gamma2"})
      t.forbid(k, "applies only to shape = \"composite\"; remove it or set shape = \"composite\"");
    g.r2_over_r1 = 0.5;
    g.gamma2_rad = 0.0;
  }
  const auto dist = t.choice("size_distribution", {"single", "lognormal", "file"}).value_or("single");
  g.r1_m = t.number("r1_m");
  if (g.r1_m) {
    t.require(*g.r1_m > 0.0, "r1_m", "must be positive (m): the radius of the larger ball");
    t.require(dist == "single", "r1_m", "sizes every body alike; it cannot be combined with a size distribution");
    t.forbid("diameter_m", "cannot be given together with r1_m; keep one way of sizing the grains");
  } else if (dist != "file") {
    g.diameter_m = t.number("diameter_m", g.diameter_m);
    t.require(g.diameter_m > 0.0, "diameter_m", "must be positive (m): the volume-equivalent diameter d_n");
  }
  g.size_distribution = dist == "lognormal" ? SizeDistribution::lognormal
                        : dist == "file"    ? SizeDistribution::file
                                            : SizeDistribution::single;
  if (g.size_distribution == SizeDistribution::lognormal) {
    g.geometric_sd = t.number("geometric_sd", g.geometric_sd);
    g.truncate_sigma = t.number("truncate_sigma", g.truncate_sigma);
    t.require(g.geometric_sd > 1.0 && g.geometric_sd < 10.0, "geometric_sd", "must be in (1, 10)");
    t.require(g.truncate_sigma > 0.0, "truncate_sigma", "must be positive");
  } else {
    for (const char* k : {"geometric_sd", "truncate_sigma"})
      t.forbid(k, "applies only to size_distribution = \"lognormal\"; remove it or change the distribution");
  }
  if (g.size_distribution != SizeDistribution::file)
    t.forbid("sizes_file", "applies only to size_distribution = \"file\"; remove it or change the distribution");
  if (g.size_distribution == SizeDistribution::file) {
    const auto f = t.string("sizes_file");
    t.require(f.has_value() && !f->empty(), "sizes_file", "missing: size_distribution = \"file\" needs a CSV path");
    g.sizes_file = resolve_path(*f, base_dir);
    t.forbid("diameter_m", "is not used with size_distribution = \"file\" (the file gives every diameter); remove it");
    try {
      g.sizes_from_file = read_sizes_csv(g.sizes_file);
    } catch (const std::runtime_error& e) {
      t.require(false, "sizes_file", e.what());
    }
  }
  g.placement = t.choice("placement", {"lattice", "random"}).value_or("lattice") == "random" ? Placement::random
                                                                                            : Placement::lattice;
  g.z_min_m = t.number("z_min_m", g.z_min_m);
  g.z_max_m = t.number("z_max_m").value_or(d.height_m);
  t.require(*g.z_max_m > g.z_min_m, "z_max_m", "must be above z_min_m");
  t.require(g.z_min_m >= 0.0, "z_min_m", "the region must lie inside [0, domain.height_m]");
  t.require(*g.z_max_m <= d.height_m, "z_max_m", "the region must lie inside [0, domain.height_m]");
  g.jitter = t.number("jitter", g.jitter);
  t.require(g.jitter >= 0.0 && g.jitter <= 0.5, "jitter", "must be in [0, 0.5] (fraction of the lattice spacing)");
  g.orientation = t.choice("orientation", {"random", "aligned"}).value_or("random") == "aligned" ? Orientation::aligned
                                                                                                : Orientation::random;
  t.finish();
}

std::vector<double> numbers_or_angles(TomlTableReader& t, const std::string& key, std::vector<double> fallback,
                                     bool angles) {
  const auto n = t.array(key);
  if (!n) return fallback;
  std::vector<double> out;
  for (std::size_t i = 0; i < n->size(); ++i) {
    const toml::node& e = *n->get(i);
    std::optional<double> v;
    if (e.is_floating_point()) v = e.as_floating_point()->get();
    else if (e.is_integer()) v = static_cast<double>(e.as_integer()->get());
    else if (angles && e.is_string()) {
      try {
        v = parse_angle(e.as_string()->get());
      } catch (const std::invalid_argument& err) {
        t.require(false, key, err.what());
      }
    }
    t.require(v.has_value() && std::isfinite(*v), key,
              angles ? "expected a list of angles (radians or strings like \"0.625pi\")" : "expected a list of numbers");
    out.push_back(*v);
  }
  t.require(!out.empty(), key, "must not be empty");
  return out;
}

void read_free_stream(TomlTableReader& t, FreeStreamSpec& f, const std::string& base_dir) {
  const auto kind = t.choice("kind", {"none", "sine", "half_sine_pulse", "series", "steady"}).value_or("none");
  f.kind = kind == "sine"              ? FreeStreamKind::sine
           : kind == "half_sine_pulse" ? FreeStreamKind::half_sine_pulse
           : kind == "series"          ? FreeStreamKind::series
           : kind == "steady"          ? FreeStreamKind::steady
                                       : FreeStreamKind::none;
  const bool wave = f.kind == FreeStreamKind::sine || f.kind == FreeStreamKind::half_sine_pulse;
  const std::string why = "it does not apply to kind = \"" + kind + "\"";
  if (!wave) t.forbid("amplitude_m_per_s", why);
  if (!wave) t.forbid("period_s", why);
  if (f.kind != FreeStreamKind::sine) t.forbid("phase_rad", why);
  if (f.kind != FreeStreamKind::steady) t.forbid("pressure_gradient_m_per_s2", why);
  if (f.kind != FreeStreamKind::series) t.forbid("file", why);
  f.amplitude_m_per_s = t.number("amplitude_m_per_s", f.amplitude_m_per_s);
  f.period_s = t.number("period_s", f.period_s);
  f.phase_rad = t.angle("phase_rad").value_or(f.phase_rad);
  f.pressure_gradient_m_per_s2 = t.number("pressure_gradient_m_per_s2", f.pressure_gradient_m_per_s2);
  t.require(std::isfinite(f.amplitude_m_per_s), "amplitude_m_per_s", "must be finite (m/s)");
  t.require(f.period_s > 0.0, "period_s", "must be positive (s)");
  if (f.kind == FreeStreamKind::series) {
    const auto file = t.string("file");
    t.require(file.has_value() && !file->empty(), "file",
              "missing: a CSV with columns time_s and velocity_m_per_s (a relative path is relative to the case file)");
    f.series_file = resolve_path(*file, base_dir);
    std::vector<std::vector<double>> cols;
    std::vector<std::size_t> lines;
    try {
      cols = read_csv_columns(f.series_file, {"time_s", "velocity_m_per_s"}, "free-stream series", nullptr,
                              "finite number", &lines);
    } catch (const std::runtime_error& e) {
      t.require(false, "file", e.what());
    }
    f.series_time_s = cols[0];
    f.series_velocity_m_per_s = cols[1];
    t.require(f.series_time_s.size() >= 2, "file", f.series_file + ": needs at least two rows (time_s, velocity_m_per_s)");
    for (std::size_t k = 1; k < f.series_time_s.size(); ++k) {
      if (f.series_time_s[k] > f.series_time_s[k - 1]) continue;
      std::ostringstream m;
      m << f.series_file << ": time_s must increase from row to row (data row " << k + 1 << ", on line " << lines[k]
        << ": " << f.series_time_s[k] << " s after " << f.series_time_s[k - 1] << " s)";
      t.require(false, "file", m.str());
    }
  }
  t.finish();
}

void read_fluid(TomlTableReader& t, FluidSpec& f, const std::string& base_dir) {
  auto& c = f.column;
  c.slabs = count_in(t, "slabs", 1, 1000000, c.slabs);
  c.slab_thickness_m = t.number("slab_thickness_m", c.slab_thickness_m);
  c.density_kg_per_m3 = t.number("density_kg_per_m3", c.density_kg_per_m3);
  c.kinematic_viscosity_m2_per_s = t.number("kinematic_viscosity_m2_per_s", c.kinematic_viscosity_m2_per_s);
  c.mixing_length = t.boolean("mixing_length").value_or(c.mixing_length);
  c.von_karman = t.number("von_karman", c.von_karman);
  c.packed_concentration = t.number("packed_concentration", c.packed_concentration);
  const auto top = t.choice("top", {"stress_free", "free_stream"}).value_or("stress_free");
  c.top = top == "free_stream" ? FluidTop::free_stream : FluidTop::stress_free;
  auto& k = f.coupling;
  k.added_mass_coefficient = t.number("added_mass_coefficient", k.added_mass_coefficient);
  k.concentration_cap = t.number("concentration_cap", k.concentration_cap);
  const auto rule = t.choice("concentration_rule", {"centre_of_mass", "volume_slice"}).value_or("centre_of_mass");
  k.rule = rule == "volume_slice" ? ConcentrationRule::volume_slice : ConcentrationRule::centre_of_mass;
  const auto at_grain = t.choice("velocity_at_grain", {"cm_slab", "interpolated"}).value_or("cm_slab");
  k.velocity_at_grain = at_grain == "interpolated" ? FluidVelocityAtGrain::interpolated : FluidVelocityAtGrain::cm_slab;
  t.require(c.slab_thickness_m > 0.0, "slab_thickness_m", "must be positive (m; the paper uses 0.001)");
  t.require(c.density_kg_per_m3 > 0.0, "density_kg_per_m3", "must be positive (kg/m^3; water is 1000)");
  t.require(c.kinematic_viscosity_m2_per_s > 0.0, "kinematic_viscosity_m2_per_s", "must be positive (m^2/s; water is 1e-6)");
  t.require(c.von_karman > 0.0 && c.von_karman < 1.0, "von_karman", "must be in (0, 1) (0.41)");
  t.require(c.packed_concentration > 0.0 && c.packed_concentration < 1.0, "packed_concentration", "must be in (0, 1) (0.6)");
  t.require(k.added_mass_coefficient >= 0.0 && k.added_mass_coefficient <= 10.0, "added_mass_coefficient",
            "must be in [0, 10] (0.5 for a sphere)");
  t.require(k.concentration_cap > 0.0 && k.concentration_cap < 0.79, "concentration_cap",
            "must be in (0, 0.79): c* = (1 - c - c^2/3)^(-5/2) diverges at c = 0.791");
  if (auto s = t.table("free_stream")) read_free_stream(*s, f.free_stream, base_dir);
  t.require(f.free_stream.kind != FreeStreamKind::none || c.top != FluidTop::free_stream, "top",
            "\"free_stream\" needs a [fluid.free_stream] with a kind other than \"none\"");
  t.finish();
}

void read_sheet_flow(TomlTableReader& t, CaseSpec& c) {
  SheetFlowSpec f;
  f.settle_s = t.number("settle_s", f.settle_s);
  f.periods = count_in(t, "periods", 1, 100000, f.periods);
  if (const auto n = t.integer("discarded_periods")) {
    t.require(*n >= 0 && static_cast<std::size_t>(*n) < f.periods, "discarded_periods",
              "must be >= 0 and leave at least one scored period (below periods)");
    f.discarded_periods = static_cast<std::size_t>(*n);
  }
  t.require(f.discarded_periods < f.periods, "periods", "must exceed discarded_periods (at least one period is scored)");
  f.profile_phases = count_in(t, "profile_phases", 0, 1000, f.profile_phases);
  f.bin_m = t.number("bin_m", f.bin_m);
  f.sheet_concentration = t.number("sheet_concentration", f.sheet_concentration);
  f.bed_concentration = t.number("bed_concentration", f.bed_concentration);
  f.moving_fraction = t.number("moving_fraction", f.moving_fraction);
  t.require(f.settle_s >= 0.0, "settle_s", "must be >= 0 (s)");
  t.require(f.bin_m > 0.0, "bin_m", "must be positive (m)");
  t.require(f.sheet_concentration > 0.0 && f.sheet_concentration < f.bed_concentration, "sheet_concentration",
            "must be in (0, bed_concentration) (0.08: the sheet layer's upper edge)");
  t.require(f.bed_concentration < 1.0, "bed_concentration", "must be below 1 (0.3)");
  t.require(f.moving_fraction > 0.0 && f.moving_fraction < 1.0, "moving_fraction", "must be in (0, 1)");
  t.finish();
  c.sheet_flow = f;
}

void read_critical_angle(TomlTableReader& t, CaseSpec& c) {
  CriticalAngleSpec a;
  a.gamma2_rad = numbers_or_angles(t, "gamma2", a.gamma2_rad, true);
  a.r2_over_r1 = numbers_or_angles(t, "r2_over_r1", a.r2_over_r1, false);
  for (const double g : a.gamma2_rad)
    t.require(g >= 0.0 && g <= std::numbers::pi + 1e-9, "gamma2", "every angle must be in [0, pi]");
  for (const double r : a.r2_over_r1) t.require(r > 0.0 && r <= 1.0, "r2_over_r1", "every ratio must be in (0, 1]");
  a.repeats = count_in(t, "repeats", 1, 10000, a.repeats);
  a.settle_s = t.number("settle_s", a.settle_s);
  a.step_deg = t.number("step_deg", a.step_deg);
  a.hold_s = t.number("hold_s", a.hold_s);
  a.coarse_step_deg = t.number("coarse_step_deg", a.coarse_step_deg);
  a.start_deg = t.number("start_deg", a.start_deg);
  a.max_deg = t.number("max_deg", a.max_deg);
  a.failure_displacement = t.number("failure_displacement", a.failure_displacement);
  // A bracketing run's holds depend on its criterion, so no stricter one can be read from them; the run's own
  // (slip_displacement = failure_displacement) is accepted, so that a sweep can turn a plain base case into one.
  const std::optional<double> slip = t.number("slip_displacement");
  t.require(a.plain_protocol() || !slip || *slip == a.failure_displacement, "slip_displacement",
            "applies only to the plain protocol (coarse_step_deg = 0): a bracketing run's holds depend on its "
            "criterion; remove it, set it to failure_displacement, or set coarse_step_deg = 0");
  a.slip_displacement = slip.value_or(std::min(a.slip_displacement, a.failure_displacement));
  a.repose_step_deg = t.number("repose_step_deg", a.repose_step_deg);
  a.rest_speed = t.number("rest_speed", a.rest_speed);
  a.end_hold_at_rest = t.boolean("end_hold_at_rest").value_or(a.end_hold_at_rest);
  a.min_hold_s = t.number("min_hold_s", std::min(a.min_hold_s, a.hold_s));
  t.require(a.settle_s >= 0.0, "settle_s", "must be >= 0 (s)");
  t.require(a.step_deg > 0.0 && a.step_deg <= 10.0, "step_deg", "must be in (0, 10] degrees");
  t.require(a.hold_s > 0.0, "hold_s", "must be positive (s)");
  t.require(a.plain_protocol() || a.coarse_step_deg > a.step_deg, "coarse_step_deg",
            "must be 0 (plain protocol) or larger than step_deg");
  t.require(a.start_deg >= 0.0 && a.start_deg < a.max_deg, "start_deg", "must be in [0, max_deg)");
  t.require(a.max_deg > 0.0 && a.max_deg < 90.0, "max_deg", "must be in (0, 90) degrees");
  t.require(a.failure_displacement > 0.0, "failure_displacement", "must be positive (grain diameters)");
  t.require(a.slip_displacement > 0.0 && a.slip_displacement <= a.failure_displacement, "slip_displacement",
            "must be in (0, failure_displacement] grain diameters (a stricter criterion than the run's)");
  t.require(a.repose_step_deg >= 0.0, "repose_step_deg", "must be >= 0 degrees (0: no repose measurement)");
  t.require(a.rest_speed >= 0.0 && a.rest_speed < a.failure_displacement, "rest_speed",
            "must be in [0, failure_displacement) grain diameters per second (0: never test for rest)");
  t.require(!a.end_hold_at_rest || a.rest_speed > 0.0, "end_hold_at_rest", "needs rest_speed > 0");
  t.require(a.min_hold_s >= 0.0 && a.min_hold_s <= a.hold_s, "min_hold_s", "must be in [0, hold_s] (s)");
  t.finish();
  c.critical_angle = a;
}

}  // namespace

CaseSpec read_case_text(const std::string& text, const std::string& source_name, const std::string& base_dir) {
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    std::ostringstream m;
    m << source_name << ":" << e.source().begin.line << ":" << e.source().begin.column
      << ": not valid TOML: " << e.description();
    throw CaseError(m.str());
  }
  CaseSpec c;
  TomlTableReader t(root, "", source_name);
  c.title = t.string("title").value_or(c.title);
  if (const auto s = t.integer("seed")) {
    t.require(*s >= 0, "seed", "must be a non-negative integer");
    c.seed = static_cast<std::uint64_t>(*s);
  }
  if (auto d = t.table("domain")) read_domain(*d, c.domain);
  // The law first: it decides which material keys belong.
  if (auto k = t.table("contact")) {
    if (k->choice("law", {"linear_spring_dashpot", "hertz_mindlin"}).value_or("") == "hertz_mindlin")
      c.material.law = ContactLawKind::hertz_mindlin;
    c.contact.hidden_cap_filter = k->boolean("hidden_cap_filter").value_or(true);
    k->finish();
  }
  if (auto m = t.table("material")) read_material(*m, c.material);
  else c.material.contact.tangential_stiffness = kDefaultTangentialToNormalStiffness * c.material.contact.normal_stiffness;
  c.material.hertz.restitution = c.material.contact.restitution;  // e and mu are read once, for either law
  c.material.hertz.friction = c.material.contact.friction;
  // Without a `walls` key the bed rests on a floor at z = 0; `walls = []` means none.
  if (!root.contains("walls")) c.walls.push_back(WallSpec{});
  for (auto& w : t.array_of_tables("walls")) {
    WallSpec s;
    s.point_m = w.vec3("point_m").value_or(s.point_m);
    s.normal = w.vec3("normal").value_or(s.normal);
    w.require(norm(s.normal) > 0.0, "normal", "must be a non-zero vector (it is normalised)");
    // A normal that is already unit up to round-off is kept as given, so the resolved case reads back equal.
    if (std::abs(norm(s.normal) - 1.0) > 1e-12) s.normal = s.normal / norm(s.normal);
    w.finish();
    c.walls.push_back(s);
  }
  if (auto f = t.table("fixed_layer")) {
    auto& l = c.fixed_layer;
    l.ball_diameter_m = f->required_number("ball_diameter_m");
    l.z_m = f->number("z_m", 0.5 * l.ball_diameter_m);
    l.spacing_m = f->number("spacing_m", l.ball_diameter_m);
    f->require(l.ball_diameter_m > 0.0, "ball_diameter_m", "must be positive (m)");
    f->require(l.spacing_m >= l.ball_diameter_m, "spacing_m", "must be at least ball_diameter_m (fixed balls may not overlap)");
    f->finish();
  }
  if (auto f = t.table("fixed_row")) {
    auto& r = c.fixed_row;
    r.ball_diameter_m = f->required_number("ball_diameter_m");
    r.x_m = f->number("x_m", 0.0);
    r.z_m = f->number("z_m", 0.5 * r.ball_diameter_m);
    f->require(r.ball_diameter_m > 0.0, "ball_diameter_m", "must be positive (m)");
    f->require(r.x_m >= 0.0 && r.x_m < c.domain.length_x_m, "x_m", "must lie in [0, domain.length_x_m)");
    f->finish();
  }
  for (auto& b : t.array_of_tables("fixed_balls")) {
    FixedBallSpec s;
    s.position_m = b.vec3("position_m").value_or(s.position_m);
    s.radius_m = b.required_number("radius_m");
    b.require(s.radius_m > 0.0, "radius_m", "must be positive (m)");
    b.finish();
    c.fixed_balls.push_back(s);
  }
  for (auto& g : t.array_of_tables("grains")) {
    GrainGroupSpec s;
    read_grains(g, s, c.domain, base_dir);
    c.grains.push_back(s);
  }
  if (auto s = t.table("initial_state")) {
    const auto f = s->string("file");
    s->require(f.has_value() && !f->empty(), "file", "missing: path of a final_state.csv written by an earlier run");
    c.initial_state_file = resolve_path(*f, base_dir);
    s->finish();
    t.require(c.grains.empty() && c.fixed_balls.empty() && c.fixed_layer.ball_diameter_m == 0.0 &&
                  c.fixed_row.ball_diameter_m == 0.0,
              "initial_state",
              "an initial state supplies every body: remove [[grains]], [[fixed_balls]], [fixed_layer] and [fixed_row]");
    std::error_code unreadable;  // a name the file system refuses (too long, bad bytes) is "no such file" too
    s->require(std::filesystem::is_regular_file(c.initial_state_file, unreadable), "file",
               "no state file " + c.initial_state_file +
                   " (a relative path is relative to the case file's folder); run the case that writes it first");
  }
  if (auto f = t.table("fluid")) {
    c.fluid.emplace();
    read_fluid(*f, *c.fluid, base_dir);
  }
  t.require(!c.grains.empty() || !c.initial_state_file.empty() || c.fluid, "grains",
            "the case has no bodies: add a [[grains]] group or an [initial_state] (or a [fluid] for a fluid-only run)");
  if (auto s = t.table("time")) {
    c.time.duration_s = s->number("duration_s", c.time.duration_s);
    c.time.dt_s = s->number("dt_s");
    c.time.steps_per_contact = s->number("steps_per_contact", c.time.steps_per_contact);
    c.time.skin_fraction = s->number("skin_fraction", c.time.skin_fraction);
    s->require(c.time.duration_s >= 0.0, "duration_s", "must be >= 0 (s)");
    s->require(!c.time.dt_s || *c.time.dt_s > 0.0, "dt_s", "must be positive (s); remove it to derive dt from the contact time");
    s->require(c.time.steps_per_contact >= 20.0, "steps_per_contact", "must be at least 20 (SPEC: dt = t_c / N, N >= 20)");
    s->require(c.time.skin_fraction > 0.0 && c.time.skin_fraction <= 1.0, "skin_fraction", "must be in (0, 1]");
    s->finish();
  }
  if (auto s = t.table("output")) {
    c.output.interval_s = s->number("interval_s", c.output.interval_s);
    c.output.snapshot_interval_s = s->number("snapshot_interval_s", c.output.snapshot_interval_s);
    c.output.directory = s->string("directory").value_or(c.output.directory);
    s->require(c.output.interval_s > 0.0, "interval_s", "must be positive (s)");
    s->require(!c.output.directory.empty(), "directory",
               "must not be empty: the folder the run writes (default " + OutputSpec{}.directory + ")");
    s->require(c.output.snapshot_interval_s >= 0.0, "snapshot_interval_s",
               "must be zero (no snapshots) or positive (s)");
    s->finish();
  }
  if (auto s = t.table("sheet_flow")) {
    read_sheet_flow(*s, c);
    const bool wave = c.fluid && (c.fluid->free_stream.kind == FreeStreamKind::sine ||
                                  c.fluid->free_stream.kind == FreeStreamKind::half_sine_pulse);
    t.require(wave, "sheet_flow",
              "needs a [fluid] whose [fluid.free_stream] kind is \"sine\" or \"half_sine_pulse\" (its period sets the cycles)");
  }
  if (auto s = t.table("critical_angle")) {
    read_critical_angle(*s, c);
    t.require(c.grains.size() == 1, "grains",
              "the critical-angle experiment needs exactly one [[grains]] group (the swept shape replaces its shape)");
  }
  t.finish();
  return c;
}

CaseSpec read_case_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw CaseError(path + ": cannot open the case file (does it exist and is it readable?)");
  std::ostringstream text;
  text << in.rdbuf();
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return read_case_text(text.str(), path, dir.empty() ? "." : dir);
}

namespace {

toml::array to_array(const Vec3& v) { return toml::array{v.x, v.y, v.z}; }

}  // namespace

std::string write_case_toml(const CaseSpec& c) {
  toml::table root;
  root.insert("title", c.title);
  root.insert("seed", static_cast<std::int64_t>(c.seed));
  root.insert("domain", toml::table{{"length_x_m", c.domain.length_x_m},
                                    {"length_y_m", c.domain.length_y_m},
                                    {"height_m", c.domain.height_m},
                                    {"gravity_m_per_s2", to_array(c.domain.gravity_m_per_s2)},
                                    {"bed_slope", c.domain.bed_slope}});
  const auto& k = c.material.contact;
  const bool hertz = c.material.law == ContactLawKind::hertz_mindlin;
  if (hertz) {
    const auto& h = c.material.hertz;
    root.insert("material", toml::table{{"density_kg_per_m3", c.material.density_kg_per_m3},
                                        {"youngs_modulus_Pa", h.youngs_modulus},
                                        {"poisson_ratio", h.poisson_ratio},
                                        {"impact_speed_m_per_s", h.impact_speed},
                                        {"restitution", k.restitution},
                                        {"friction", k.friction}});
  } else {
    root.insert("material", toml::table{{"density_kg_per_m3", c.material.density_kg_per_m3},
                                        {"normal_stiffness_N_per_m", k.normal_stiffness},
                                        {"tangential_stiffness_N_per_m", k.tangential_stiffness},
                                        {"restitution", k.restitution},
                                        {"friction", k.friction},
                                        {"tangential_damping_ratio", k.tangential_damping_ratio},
                                        {"rolling_friction", k.rolling_friction}});
  }
  root.insert("contact", toml::table{{"law", hertz ? "hertz_mindlin" : "linear_spring_dashpot"},
                                     {"hidden_cap_filter", c.contact.hidden_cap_filter}});
  toml::array walls;
  for (const auto& w : c.walls) walls.push_back(toml::table{{"point_m", to_array(w.point_m)}, {"normal", to_array(w.normal)}});
  root.insert("walls", walls);
  if (c.fixed_layer.ball_diameter_m > 0.0) {
    root.insert("fixed_layer", toml::table{{"ball_diameter_m", c.fixed_layer.ball_diameter_m},
                                           {"z_m", c.fixed_layer.z_m},
                                           {"spacing_m", c.fixed_layer.spacing_m}});
  }
  if (c.fixed_row.ball_diameter_m > 0.0) {
    root.insert("fixed_row", toml::table{{"ball_diameter_m", c.fixed_row.ball_diameter_m},
                                         {"x_m", c.fixed_row.x_m},
                                         {"z_m", c.fixed_row.z_m}});
  }
  toml::array fixed;
  for (const auto& f : c.fixed_balls) fixed.push_back(toml::table{{"position_m", to_array(f.position_m)}, {"radius_m", f.radius_m}});
  if (!fixed.empty()) root.insert("fixed_balls", fixed);
  toml::array grains;
  for (const auto& g : c.grains) {
    toml::table t{{"count", static_cast<std::int64_t>(g.count)},
                  {"shape", g.shape == ShapeKind::sphere ? "sphere" : "composite"},
                  {"placement", g.placement == Placement::random ? "random" : "lattice"},
                  {"z_min_m", g.z_min_m},
                  {"z_max_m", g.z_max_m.value_or(c.domain.height_m)},
                  {"jitter", g.jitter},
                  {"orientation", g.orientation == Orientation::aligned ? "aligned" : "random"}};
    if (g.r1_m) t.insert("r1_m", *g.r1_m);
    else if (g.size_distribution != SizeDistribution::file) t.insert("diameter_m", g.diameter_m);
    if (g.shape == ShapeKind::composite) {
      t.insert("r2_over_r1", g.r2_over_r1);
      t.insert("gamma2", g.gamma2_rad);
    }
    switch (g.size_distribution) {
      case SizeDistribution::single: t.insert("size_distribution", "single"); break;
      case SizeDistribution::lognormal:
        t.insert("size_distribution", "lognormal");
        t.insert("geometric_sd", g.geometric_sd);
        t.insert("truncate_sigma", g.truncate_sigma);
        break;
      case SizeDistribution::file:
        t.insert("size_distribution", "file");
        t.insert("sizes_file", std::filesystem::absolute(g.sizes_file).string());
        break;
    }
    grains.push_back(t);
  }
  if (!grains.empty()) root.insert("grains", grains);
  if (!c.initial_state_file.empty())
    root.insert("initial_state", toml::table{{"file", std::filesystem::absolute(c.initial_state_file).string()}});
  toml::table time{{"duration_s", c.time.duration_s},
                   {"steps_per_contact", c.time.steps_per_contact},
                   {"skin_fraction", c.time.skin_fraction}};
  if (c.time.dt_s) time.insert("dt_s", *c.time.dt_s);
  root.insert("time", time);
  root.insert("output", toml::table{{"interval_s", c.output.interval_s},
                                    {"snapshot_interval_s", c.output.snapshot_interval_s},
                                    {"directory", c.output.directory}});
  if (const auto& f = c.fluid) {
    const auto& col = f->column;
    const auto& cp = f->coupling;
    toml::table fluid{{"slabs", static_cast<std::int64_t>(col.slabs)},
                      {"slab_thickness_m", col.slab_thickness_m},
                      {"density_kg_per_m3", col.density_kg_per_m3},
                      {"kinematic_viscosity_m2_per_s", col.kinematic_viscosity_m2_per_s},
                      {"mixing_length", col.mixing_length},
                      {"von_karman", col.von_karman},
                      {"packed_concentration", col.packed_concentration},
                      {"top", col.top == FluidTop::free_stream ? "free_stream" : "stress_free"},
                      {"added_mass_coefficient", cp.added_mass_coefficient},
                      {"concentration_cap", cp.concentration_cap},
                      {"concentration_rule", cp.rule == ConcentrationRule::volume_slice ? "volume_slice" : "centre_of_mass"},
                      {"velocity_at_grain",
                       cp.velocity_at_grain == FluidVelocityAtGrain::interpolated ? "interpolated" : "cm_slab"}};
    const auto& fs = f->free_stream;
    toml::table stream;
    switch (fs.kind) {
      case FreeStreamKind::none:
        stream.insert("kind", "none");
        break;
      case FreeStreamKind::sine:
        stream = toml::table{{"kind", "sine"}, {"amplitude_m_per_s", fs.amplitude_m_per_s}, {"period_s", fs.period_s},
                             {"phase_rad", fs.phase_rad}};
        break;
      case FreeStreamKind::half_sine_pulse:
        stream = toml::table{{"kind", "half_sine_pulse"}, {"amplitude_m_per_s", fs.amplitude_m_per_s}, {"period_s", fs.period_s}};
        break;
      case FreeStreamKind::series:
        stream = toml::table{{"kind", "series"}, {"file", fs.series_file}};
        break;
      case FreeStreamKind::steady:
        stream = toml::table{{"kind", "steady"}, {"pressure_gradient_m_per_s2", fs.pressure_gradient_m_per_s2}};
        break;
    }
    fluid.insert("free_stream", stream);
    root.insert("fluid", fluid);
  }
  if (const auto& f = c.sheet_flow) {
    root.insert("sheet_flow", toml::table{{"settle_s", f->settle_s},
                                          {"periods", static_cast<std::int64_t>(f->periods)},
                                          {"discarded_periods", static_cast<std::int64_t>(f->discarded_periods)},
                                          {"profile_phases", static_cast<std::int64_t>(f->profile_phases)},
                                          {"bin_m", f->bin_m},
                                          {"sheet_concentration", f->sheet_concentration},
                                          {"bed_concentration", f->bed_concentration},
                                          {"moving_fraction", f->moving_fraction}});
  }
  if (const auto& a = c.critical_angle) {
    toml::array g2, ratio;
    for (const double g : a->gamma2_rad) g2.push_back(g);
    for (const double r : a->r2_over_r1) ratio.push_back(r);
    root.insert("critical_angle", toml::table{{"gamma2", g2},
                                              {"r2_over_r1", ratio},
                                              {"repeats", static_cast<std::int64_t>(a->repeats)},
                                              {"settle_s", a->settle_s},
                                              {"step_deg", a->step_deg},
                                              {"hold_s", a->hold_s},
                                              {"coarse_step_deg", a->coarse_step_deg},
                                              {"start_deg", a->start_deg},
                                              {"max_deg", a->max_deg},
                                              {"failure_displacement", a->failure_displacement},
                                              {"repose_step_deg", a->repose_step_deg},
                                              {"rest_speed", a->rest_speed},
                                              {"end_hold_at_rest", a->end_hold_at_rest},
                                              {"min_hold_s", a->min_hold_s}});
    if (a->plain_protocol())
      root["critical_angle"].as_table()->insert("slip_displacement", a->slip_displacement);
  }
  std::ostringstream out;
  out << "# Resolved case: every key with its value, defaults made explicit (sheetflow " SHEETFLOW_VERSION ").\n";
  out << root << '\n';
  return out.str();
}

}  // namespace sheetflow
