// `sheetflow shape`: prints the geometry, mass properties and shape factors of one composite grain (SPEC §1).
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <numbers>
#include <ostream>
#include <stdexcept>
#include <string>

#include "sheetflow/app/commands.hpp"
#include "sheetflow/shape/composite_shape.hpp"

namespace sheetflow::app {

namespace {

struct ShapeOptions {
  double r1_m = 0.0;
  double r2_m = 0.0;
  double d_n_m = 0.0;
  double r2_over_r1 = 0.0;
  std::string gamma2;
  double density_kg_per_m3 = 2650.0;
  bool json = false;
};

constexpr double degrees_per_radian = 180.0 / std::numbers::pi;

// One JSON object, full double precision, keys as documented in `sheetflow shape --help`.
void write_json(std::ostream& out, const CompositeShape& shape, double density) {
  const Vec3 inertia = shape.inertia_cm(density);
  const ShapeFactors factors = shape.shape_factors();
  const auto saved_precision = out.precision(std::numeric_limits<double>::max_digits10);
  out << "{\n"
      << "  \"r1\": " << shape.r1() << ",\n"
      << "  \"r2\": " << shape.r2() << ",\n"
      << "  \"gamma2\": " << shape.gamma2() << ",\n"
      << "  \"density\": " << density << ",\n"
      << "  \"gamma1\": " << shape.gamma1() << ",\n"
      << "  \"volume\": " << shape.volume() << ",\n"
      << "  \"z_cm\": " << shape.z_cm() << ",\n"
      << "  \"inertia_cm\": [" << inertia.x << ", " << inertia.y << ", " << inertia.z << "],\n"
      << "  \"length\": " << shape.length() << ",\n"
      << "  \"width\": " << shape.width() << ",\n"
      << "  \"d_n\": " << shape.equivalent_diameter() << ",\n"
      << "  \"surface_area\": " << shape.surface_area() << ",\n"
      << "  \"corey\": " << factors.corey << ",\n"
      << "  \"mps\": " << factors.mps << ",\n"
      << "  \"wadell_operational\": " << factors.wadell_operational << ",\n"
      << "  \"wadell_true\": " << factors.wadell_true << ",\n"
      << "  \"krumbein\": " << factors.krumbein << ",\n"
      << "  \"mass\": " << shape.mass(density) << "\n"
      << "}\n";
  out.precision(saved_precision);
}

void write_human(std::ostream& out, const CompositeShape& shape, double density) {
  const Vec3 inertia = shape.inertia_cm(density);
  const ShapeFactors factors = shape.shape_factors();
  const auto row = [&out](const char* label) -> std::ostream& {
    return out << "  " << std::left << std::setw(34) << label << std::right;
  };
  const auto saved_precision = out.precision(7);
  out << shape.describe() << ", density " << density << " kg/m^3\n";
  row("gamma1") << shape.gamma1() << " rad (" << shape.gamma1() * degrees_per_radian << " deg)\n";
  row("gamma2") << shape.gamma2() << " rad (" << shape.gamma2() * degrees_per_radian << " deg)\n";
  row("volume V") << shape.volume() << " m^3\n";
  row("mass M") << shape.mass(density) << " kg\n";
  row("centre of mass z_cm (disc frame)") << shape.z_cm() << " m\n";
  row("ball centres z_c1, z_c2") << shape.ball1_centre_z() << " m, " << shape.ball2_centre_z() << " m\n";
  row("inertia about CM I'1, I'2") << inertia.x << " kg m^2, " << inertia.y << " kg m^2\n";
  row("inertia about the axis I'3") << inertia.z << " kg m^2\n";
  row("length a") << shape.length() << " m\n";
  row("width b = c") << shape.width() << " m\n";
  row("equivalent diameter d_n") << shape.equivalent_diameter() << " m\n";
  row("surface area S") << shape.surface_area() << " m^2\n";
  out.precision(5);
  row("Corey c/sqrt(ab)") << factors.corey << '\n';
  row("max. projection sphericity") << factors.mps << '\n';
  row("Wadell operational d_n/a") << factors.wadell_operational << '\n';
  row("Wadell true pi^(1/3)(6V)^(2/3)/S") << factors.wadell_true << '\n';
  row("Krumbein (bc/a^2)^(1/3)") << factors.krumbein
                                 << "  (the value the paper's figure 3 labels CSF; SPEC §1 erratum)\n";
  out.precision(saved_precision);
}

}  // namespace

void add_shape_command(CLI::App& cli) {
  auto options = std::make_shared<ShapeOptions>();
  CLI::App* shape = cli.add_subcommand(
      "shape", "Print volume, centre of mass, principal moments and shape factors of one composite grain");
  shape->footer(
      "Size the grain either by its radii (--r1, --r2) or by its volume-equivalent diameter and radius ratio "
      "(--d-n, --ratio). Angles in radians or as multiples of pi: 1.9635, 0.625pi, 5pi/8, pi.\n"
      "--json prints one object with keys r1, r2, gamma2, density, gamma1, volume, z_cm, inertia_cm "
      "([I'1, I'2, I'3] about the centre of mass, kg m^2), length, width, d_n, surface_area, corey, mps, "
      "wadell_operational, wadell_true, krumbein, mass (SI units).\n");
  CLI::Option* r1 = shape->add_option("--r1", options->r1_m, "radius of ball 1, the larger ball (m)");
  CLI::Option* r2 = shape->add_option("--r2", options->r2_m, "radius of ball 2, the smaller ball (m)");
  CLI::Option* d_n = shape->add_option("--d-n", options->d_n_m, "volume-equivalent diameter to size the grain to (m)");
  CLI::Option* ratio = shape->add_option("--ratio", options->r2_over_r1, "radius ratio r2/r1 in (0, 1]");
  shape->add_option("--gamma2", options->gamma2, "shape angle gamma2 in [0, pi]: 0 sphere, pi touching balls")
      ->required();
  shape->add_option("--density", options->density_kg_per_m3, "grain density (kg/m^3)")->capture_default_str();
  shape->add_flag("--json", options->json, "print one JSON object instead of a table");
  r1->needs(r2)->excludes(d_n)->excludes(ratio);
  r2->needs(r1);
  d_n->needs(ratio);
  ratio->needs(d_n);

  shape->callback([options, r1, d_n]() {
    if (r1->count() == 0 && d_n->count() == 0) {
      throw std::invalid_argument("shape: give the grain's size, either --r1 and --r2 (m) or --d-n (m) and --ratio");
    }
    if (!(std::isfinite(options->density_kg_per_m3) && options->density_kg_per_m3 > 0.0)) {
      throw std::invalid_argument("shape: --density " + std::to_string(options->density_kg_per_m3) +
                                  " is not a positive density in kg/m^3");
    }
    const double gamma2 = parse_angle(options->gamma2);
    const CompositeShape grain =
        r1->count() > 0 ? CompositeShape(options->r1_m, options->r2_m, gamma2)
                        : CompositeShape::with_equivalent_diameter(options->d_n_m, options->r2_over_r1, gamma2);
    if (options->json) {
      write_json(std::cout, grain, options->density_kg_per_m3);
    } else {
      write_human(std::cout, grain, options->density_kg_per_m3);
    }
  });
}

}  // namespace sheetflow::app
