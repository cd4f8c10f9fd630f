// Scene generation: lattice or random placement of grain groups, size distributions, fixed base, restart.
#include "sheetflow/scene/scene_builder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>

#include "sheetflow/contact/neighbour_list.hpp"
#include "sheetflow/io/state_file.hpp"
#include "sheetflow/shape/composite_shape.hpp"
#include "sheetflow/world/world_builder.hpp"

namespace sheetflow {

namespace {

using Rng = std::mt19937_64;

std::string group_key(std::size_t g, const std::string& key) {
  return "grains[" + std::to_string(g) + "]." + key;
}

// Uniformly distributed rotation (Shoemake 1992).
Quat random_orientation(Rng& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double u1 = u(rng), u2 = 2.0 * std::numbers::pi * u(rng), u3 = 2.0 * std::numbers::pi * u(rng);
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  return {b * std::cos(u3), a * std::sin(u2), a * std::cos(u2), b * std::sin(u3)};
}

std::vector<double> draw_diameters(const GrainGroupSpec& g, Rng& rng) {
  std::vector<double> d(g.count, g.diameter_m);
  if (g.size_distribution == SizeDistribution::lognormal) {
    // ln d ~ N(ln d_median, ln sigma_g), redrawn outside +- truncate_sigma.
    std::normal_distribution<double> z(0.0, 1.0);
    const double s = std::log(g.geometric_sd);
    for (double& x : d) {
      double k;
      do k = z(rng);
      while (std::abs(k) > g.truncate_sigma);
      x = g.diameter_m * std::exp(s * k);
    }
  } else if (g.size_distribution == SizeDistribution::file) {
    for (std::size_t i = 0; i < d.size(); ++i) d[i] = g.sizes_from_file[i % g.sizes_from_file.size()];
  }
  return d;
}

CompositeShape make_shape(const GrainGroupSpec& g, double d_n) {
  if (g.r1_m) {
    if (g.shape == ShapeKind::sphere || g.gamma2_rad == 0.0) return CompositeShape::sphere(*g.r1_m);
    return CompositeShape(*g.r1_m, g.r2_over_r1 * *g.r1_m, g.gamma2_rad);
  }
  if (g.shape == ShapeKind::sphere) return CompositeShape::sphere(0.5 * d_n);
  return CompositeShape::with_equivalent_diameter(d_n, g.r2_over_r1, g.gamma2_rad);
}

void add_fixed_layer(World& w, const FixedLayerSpec& l, double density) {
  if (l.ball_diameter_m <= 0.0) return;
  // The spacing is stretched so that a whole number of balls tiles each periodic length; a length that is
  // a whole number of spacings up to round-off (0.011 / 0.0011 = 9.999999999999998) holds that number.
  const double spacing = l.spacing_m > 0.0 ? l.spacing_m : l.ball_diameter_m;  // 0: touching
  const auto per_length = [spacing](double length) {
    return std::max(1, static_cast<int>(std::floor(length / spacing * (1.0 + 1e-12))));
  };
  const int nx = per_length(w.box.length_x());
  const int ny = per_length(w.box.length_y());
  const double sx = w.box.length_x() / nx, sy = w.box.length_y() / ny;
  const CompositeShape ball = CompositeShape::sphere(0.5 * l.ball_diameter_m);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      BodyInit init;
      init.position = {w.box.lo.x + (i + 0.5) * sx, w.box.lo.y + (j + 0.5) * sy, l.z_m};
      init.frozen = true;
      add_body(w, ball, density, init);
    }
}

void add_fixed_row(World& w, const FixedRowSpec& r, double density) {
  if (r.ball_diameter_m <= 0.0) return;
  const int ny = std::max(1, static_cast<int>(std::floor(w.box.length_y() / r.ball_diameter_m * (1.0 + 1e-12))));
  const double sy = w.box.length_y() / ny;
  const CompositeShape ball = CompositeShape::sphere(0.5 * r.ball_diameter_m);
  for (int j = 0; j < ny; ++j) {
    BodyInit init;
    init.position = {w.box.lo.x + r.x_m, w.box.lo.y + (j + 0.5) * sy, r.z_m};
    init.frozen = true;
    add_body(w, ball, density, init);
  }
}

void place_lattice(World& w, const GrainGroupSpec& g, std::size_t gi, const std::vector<CompositeShape>& shapes,
                   double density, Rng& rng) {
  double rho = 0.0;
  for (const auto& s : shapes) rho = std::max(rho, bounding_radius(s));
  // Offsets of +- jitter*spacing/2 per axis keep neighbours apart when spacing = 2 rho / (1 - jitter).
  const double spacing = 1.01 * 2.0 * rho / (1.0 - g.jitter);
  const int nx = static_cast<int>(std::floor(w.box.length_x() / spacing));
  const int ny = static_cast<int>(std::floor(w.box.length_y() / spacing));
  const double z_top = g.z_max_m.value();
  const int nz = static_cast<int>(std::floor((z_top - g.z_min_m) / spacing));
  // Too small for a single grain: say which length, rather than "0 sites".
  if (nx < 1 || ny < 1) {
    const bool x = nx < 1;
    std::ostringstream m;
    m << (x ? "domain.length_x_m" : "domain.length_y_m") << ": the periodic length "
      << (x ? w.box.length_x() : w.box.length_y()) << " m is shorter than one grain of grains[" << gi
      << "] (its lattice spacing is " << spacing << " m); enlarge the domain or use smaller grains";
    throw std::invalid_argument(m.str());
  }
  if (nz < 1) throw std::invalid_argument(group_key(gi, "z_max_m") + ": the region is thinner than one grain");
  const std::size_t sites = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) * static_cast<std::size_t>(nz);
  if (sites < g.count) {
    std::ostringstream m;
    m << group_key(gi, "count") << ": " << g.count << " bodies do not fit the lattice of the region: it holds "
      << sites << " sites (" << nx << " x " << ny << " x " << nz << " at spacing " << spacing
      << " m). Lower the count, raise " << group_key(gi, "z_max_m") << " or domain.height_m, or enlarge the domain.";
    throw std::invalid_argument(m.str());
  }
  const double sx = w.box.length_x() / nx, sy = w.box.length_y() / ny;
  std::uniform_real_distribution<double> u(-0.5 * g.jitter * spacing, 0.5 * g.jitter * spacing);
  for (std::size_t k = 0; k < g.count; ++k) {
    const auto ix = static_cast<int>(k % static_cast<std::size_t>(nx));
    const auto iy = static_cast<int>((k / static_cast<std::size_t>(nx)) % static_cast<std::size_t>(ny));
    const auto iz = static_cast<int>(k / (static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny)));
    BodyInit init;
    init.position = {w.box.lo.x + (ix + 0.5) * sx + u(rng), w.box.lo.y + (iy + 0.5) * sy + u(rng),
                     g.z_min_m + (iz + 0.5) * spacing + u(rng)};
    init.position = w.box.wrap(init.position);
    init.orientation = g.orientation == Orientation::random ? random_orientation(rng) : Quat{};
    add_body(w, shapes[k], density, init);
  }
}

void place_random(World& w, const GrainGroupSpec& g, std::size_t gi, const std::vector<CompositeShape>& shapes,
                  double density, Rng& rng, bool bottom_up) {
  std::vector<Vec3> centres;
  std::vector<double> radii;
  std::vector<BodyInit> inits;
  std::vector<std::size_t> shape_of;
  const double z_top = g.z_max_m.value();
  // Largest first: small grains fill the gaps the large ones leave (identical grains keep their order).
  std::vector<std::size_t> order(g.count);
  for (std::size_t k = 0; k < g.count; ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return bounding_radius(shapes[a]) > bounding_radius(shapes[b]);
  });
  for (std::size_t placed_count = 0; placed_count < g.count; ++placed_count) {
    const std::size_t k = order[placed_count];
    const double rho = bounding_radius(shapes[k]);
    if (!(z_top - g.z_min_m > 2.0 * rho))
      throw std::invalid_argument(group_key(gi, "z_max_m") + ": the region is thinner than one grain");
    std::uniform_real_distribution<double> ux(w.box.lo.x, w.box.hi.x), uy(w.box.lo.y, w.box.hi.y),
        uz(g.z_min_m + rho, z_top - rho);
    bool placed = false;
    for (int attempt = 0; attempt < 2000 && !placed; ++attempt) {
      const Vec3 p{ux(rng), uy(rng), uz(rng)};
      placed = true;
      for (std::size_t o = 0; o < centres.size() && placed; ++o) {
        const double reach = rho + radii[o];
        placed = norm2(w.box.minimum_image(p - centres[o])) >= reach * reach;
      }
      if (placed) {
        centres.push_back(p);
        radii.push_back(rho);
      }
    }
    if (!placed) {
      std::ostringstream m;
      m << group_key(gi, "count") << ": could place only " << placed_count << " of " << g.count
        << " bodies at random without overlap; lower the count, enlarge the region, or use placement = \"lattice\"";
      throw std::invalid_argument(m.str());
    }
    BodyInit init;
    init.position = centres.back();
    init.orientation = g.orientation == Orientation::random ? random_orientation(rng) : Quat{};
    inits.push_back(init);
    shape_of.push_back(k);
  }
  // bottom_up: numbered from the bottom up, as the lattice numbers them, so that the threads' contiguous
  // parts of the bodies (and of their balls and pairs) are layers of the bed sharing few contacts; else in
  // the order of placement.
  std::vector<std::size_t> numbering(inits.size());
  for (std::size_t k = 0; k < numbering.size(); ++k) numbering[k] = k;
  if (bottom_up)
    std::stable_sort(numbering.begin(), numbering.end(),
                     [&](std::size_t a, std::size_t b) { return inits[a].position.z < inits[b].position.z; });
  for (const std::size_t k : numbering) add_body(w, shapes[shape_of[k]], density, inits[k]);
}

void restore_state(World& w, const CaseSpec& spec) {
  StateFile s;
  try {
    s = read_state_file(spec.initial_state_file);
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(std::string("initial_state.file: ") + e.what());
  }
  const auto close = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b)); };
  if (!close(s.box.length_x(), w.box.length_x()) || !close(s.box.length_y(), w.box.length_y()) ||
      !close(s.box.hi.z - s.box.lo.z, w.box.hi.z - w.box.lo.z)) {
    std::ostringstream m;
    m << "initial_state.file " << spec.initial_state_file << " was saved in a box of " << s.box.length_x() << " x "
      << s.box.length_y() << " x " << (s.box.hi.z - s.box.lo.z) << " m; set [domain] to the same size";
    throw std::invalid_argument(m.str());
  }
  for (const BodyRecord& r : s.bodies) {
    const CompositeShape shape = r.gamma2_rad == 0.0 ? CompositeShape::sphere(r.r1_m)
                                                     : CompositeShape(r.r1_m, r.r2_m, r.gamma2_rad);
    BodyInit init{r.position_m, r.orientation, r.velocity_m_per_s, r.angular_velocity_rad_per_s, r.frozen};
    const std::uint32_t id = add_body(w, shape, r.density_kg_per_m3, init);
    // Exactly the saved state: add_body renormalises the quaternion and derives the angular momentum from
    // the angular velocity, both of which change the last bits. A hand-edited quaternion stays normalised.
    if (std::abs(norm(r.orientation) - 1.0) < 1e-12) w.bodies.orientation[id] = r.orientation;
    if (!r.frozen)
      w.bodies.angular_momentum[id] = r.angular_momentum_in_body_frame  // a v2 file
                                          ? carried_angular_momentum(w.bodies.orientation[id],
                                                                     w.bodies.inv_inertia[id], r.angular_momentum)
                                          : r.angular_momentum;
    update_derived_state(w, id);
  }
  w.time = s.time_s;
}

// Refuses initial overlaps of mobile bodies with anything (they would explode on the first step).
void check_initial_overlaps(const World& w) {
  double r_max = 0.0;
  for (const double r : w.balls.radius) r_max = std::max(r_max, r);
  if (r_max == 0.0) return;  // no balls (the fluid alone)
  NeighbourList list;
  list.configure(w, 1e-6 * r_max, r_max);
  list.rebuild(w);
  for (std::size_t p = 0; p < list.size(); ++p) {
    const auto i = list.first()[p], j = list.second()[p];
    const double reach = w.balls.radius[i] + w.balls.radius[j];
    const double gap = norm(w.box.minimum_image(w.balls.position[j] - w.balls.position[i])) - reach;
    if (gap < -1e-3 * reach) {
      std::ostringstream m;
      m << "initial overlap between bodies " << w.balls.body[i] << " and " << w.balls.body[j] << " (by "
        << -gap << " m): grain groups overlap each other or the fixed balls; set the groups' z_min_m above the base "
        << "and keep their regions apart";
      throw std::invalid_argument(m.str());
    }
  }
  for (std::size_t k = 0; k < w.balls.size(); ++k) {
    if (w.bodies.frozen(w.balls.body[k])) continue;
    for (const Wall& wall : w.walls) {
      if (dot(w.balls.position[k] - wall.point, wall.normal) < w.balls.radius[k]) {
        std::ostringstream m;
        m << "body " << w.balls.body[k] << " starts inside a wall (at z = " << w.balls.position[k].z
          << " m); raise its group's z_min_m";
        throw std::invalid_argument(m.str());
      }
    }
  }
}

// Mean volume-equivalent diameter (6V/pi)^(1/3) of the mobile bodies, m: the length the Verlet skin is a
// fraction of. (The smallest ball would make the skin tiny in polydisperse composite beds and rebuild the
// pair list every few tens of steps.)
double mean_grain_diameter(const Bodies& b) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b.frozen(i)) continue;
    sum += std::cbrt(6.0 * b.volume[i] / std::numbers::pi);
    ++n;
  }
  return n > 0 ? sum / static_cast<double>(n) : 0.0;
}

}  // namespace

FreeStream make_free_stream(const FreeStreamSpec& f) {
  switch (f.kind) {
    case FreeStreamKind::sine:
      return FreeStream::sine(f.amplitude_m_per_s, f.period_s, f.phase_rad);
    case FreeStreamKind::half_sine_pulse:
      return FreeStream::half_sine_pulses(f.amplitude_m_per_s, 0.5 * f.period_s, f.period_s);
    case FreeStreamKind::series:
      return FreeStream::series(f.series_time_s, f.series_velocity_m_per_s);
    case FreeStreamKind::steady:
      return FreeStream::steady(f.pressure_gradient_m_per_s2);
    case FreeStreamKind::none:
      break;
  }
  return FreeStream::steady(0.0);  // still water
}

double bounding_radius(const CompositeShape& s) {
  if (s.is_sphere()) return s.r1();
  const double zcm = s.z_cm();
  return std::max(std::abs(s.ball1_centre_z() - zcm) + s.r1(), std::abs(s.ball2_centre_z() - zcm) + s.r2());
}

World build_world(const CaseSpec& spec) {
  World w;
  w.box.lo = {0.0, 0.0, 0.0};
  w.box.hi = {spec.domain.length_x_m, spec.domain.length_y_m, spec.domain.height_m};
  w.gravity = spec.domain.gravity_m_per_s2;
  if (spec.domain.bed_slope != 0.0) {
    // tan β > 0: the bed falls towards +x (SPEC §5 sign).
    const double beta = std::atan(spec.domain.bed_slope), g = norm(spec.domain.gravity_m_per_s2);
    w.gravity = {g * std::sin(beta), 0.0, -g * std::cos(beta)};
  }
  for (const WallSpec& s : spec.walls) w.walls.push_back({s.point_m, s.normal});
  if (!spec.initial_state_file.empty()) {
    restore_state(w, spec);
    return w;
  }
  const double density = spec.material.density_kg_per_m3;
  add_fixed_layer(w, spec.fixed_layer, density);
  add_fixed_row(w, spec.fixed_row, density);
  for (const FixedBallSpec& f : spec.fixed_balls) {
    BodyInit init;
    init.position = f.position_m;
    init.frozen = true;
    add_body(w, CompositeShape::sphere(f.radius_m), density, init);
  }
  Rng rng(spec.seed);
  for (std::size_t gi = 0; gi < spec.grains.size(); ++gi) {
    const GrainGroupSpec& g = spec.grains[gi];
    std::vector<CompositeShape> shapes;
    for (const double d : draw_diameters(g, rng)) shapes.push_back(make_shape(g, d));
    if (g.placement == Placement::lattice) place_lattice(w, g, gi, shapes, density, rng);
    // A sheet-flow bed is stepped on several threads: its bodies are numbered from the bottom up (measured
    // 1.7x on two threads against 1.6x in placement order, docs/PERFORMANCE.md). Other cases keep the
    // placement order, in which their documented seeds were measured.
    else place_random(w, g, gi, shapes, density, rng, spec.sheet_flow.has_value());
  }
  check_initial_overlaps(w);
  return w;
}

EngineSetup engine_setup(const CaseSpec& spec, const World& w) {
  EngineSetup s;
  bool any_mobile = false;
  for (std::size_t i = 0; i < w.bodies.size(); ++i) any_mobile = any_mobile || !w.bodies.frozen(i);
  if (!any_mobile && spec.fluid) {
    // Fluid alone (or over a fixed bed): no contact sets the step; the diffusion is implicit.
    s.time_step.dt = spec.time.dt_s.value_or(kFluidOnlyDefaultDt_s);
    s.time_step.contact_duration = std::numeric_limits<double>::quiet_NaN();
    s.options.dt = s.time_step.dt;
    s.options.skin = 0.0;
    s.options.contact = spec.contact;
    return s;
  }
  s.lightest_pair_mass_kg = lightest_pair_reduced_mass(w.bodies);
  const auto& c = spec.material.contact;
  double tc = 0.0;
  if (spec.material.law == ContactLawKind::hertz_mindlin) {
    // The Hertz contact is shorter for lighter, smaller balls and faster impacts: the lightest body pair, two of
    // the smallest balls (R* = r/2) and the case's impact speed.
    double r_min = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < w.balls.size(); ++i)
      if (!w.bodies.frozen(w.balls.body[i])) r_min = std::min(r_min, w.balls.radius[i]);
    const HertzMindlin law(spec.material.hertz);
    tc = hertz_contact_duration(law.damping_coefficient(), law.effective_modulus(), 0.5 * r_min,
                                s.lightest_pair_mass_kg, spec.material.hertz.impact_speed);
  } else {
    tc = contact_duration(c.normal_stiffness, c.restitution, s.lightest_pair_mass_kg);
  }
  s.time_step = choose_time_step(tc, spec.time.steps_per_contact, spec.time.dt_s);
  s.options.dt = s.time_step.dt;
  s.options.skin = spec.time.skin_fraction * mean_grain_diameter(w.bodies);
  s.options.contact = spec.contact;
  return s;
}

// The column must reach above the bed it carries: the top of the bed once settled is estimated from the
// solid volume of every body (fixed ones included) packed at the column's packed concentration.
void check_column_covers_bed(const FluidSpec& f, const World& w) {
  double solid_m3 = 0.0;
  for (const double v : w.bodies.volume) solid_m3 += v;
  const FluidColumnSettings& col = f.column;
  const double bed_top_m = solid_m3 / (w.box.plan_area() * col.packed_concentration);  // above the floor
  const double top_m = static_cast<double>(col.slabs) * col.slab_thickness_m;
  if (top_m > bed_top_m) return;
  const auto needed = static_cast<long long>(std::ceil(1.5 * bed_top_m / col.slab_thickness_m));
  std::ostringstream m;
  m << "fluid.slabs: the fluid column (" << col.slabs << " slabs x " << col.slab_thickness_m << " m = " << top_m
    << " m) does not cover the bed: its bodies would settle to about " << bed_top_m
    << " m (solid volume over the footprint at fluid.packed_concentration = " << col.packed_concentration
    << "). Raise fluid.slabs to at least " << needed
    << " (half a bed depth of clear water above it) or fluid.slab_thickness_m, or use fewer grains.";
  throw std::invalid_argument(m.str());
}

std::unique_ptr<Simulation> make_simulation(const CaseSpec& spec, World world, EngineSetup* setup_out, int threads) {
  if (spec.fluid && !world.bodies.volume.empty()) check_column_covers_bed(*spec.fluid, world);
  EngineSetup s = engine_setup(spec, world);
  s.options.threads = threads;
  if (setup_out) *setup_out = s;
  std::optional<FluidCoupling> fluid;
  if (spec.fluid) fluid.emplace(FluidColumn(spec.fluid->column), make_free_stream(spec.fluid->free_stream), spec.fluid->coupling);
  ContactLaw law = spec.material.law == ContactLawKind::hertz_mindlin
                       ? ContactLaw{HertzMindlin(spec.material.hertz)}
                       : ContactLaw{LinearSpringDashpot(spec.material.contact)};
  return std::make_unique<Simulation>(std::move(world), std::move(law), s.options, std::move(fluid));
}

}  // namespace sheetflow
