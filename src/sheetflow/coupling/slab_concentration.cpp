// Slab concentrations: CM rule and spherical-slice volumes.
#include "sheetflow/coupling/slab_concentration.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sheetflow {

std::size_t slab_of(double z, double dz, std::size_t slabs) {
  if (!(z > 0.0)) return 0;
  const double k = std::floor(z / dz);
  return k >= static_cast<double>(slabs) ? slabs - 1 : static_cast<std::size_t>(k);
}

namespace {

// Volume of the part of a sphere (centre height zc, radius r) below height z.
double sphere_volume_below(double zc, double r, double z) {
  const double h = std::clamp(z - (zc - r), 0.0, 2.0 * r);  // height of the cap below z
  return std::numbers::pi * h * h * (3.0 * r - h) / 3.0;
}

}  // namespace

void slab_concentration(const World& w, double dz, ConcentrationRule rule, std::span<double> c) {
  std::fill(c.begin(), c.end(), 0.0);
  add_slab_concentration(w, dz, rule, 0, w.bodies.size(), c);
}

void add_slab_concentration(const World& w, double dz, ConcentrationRule rule, std::size_t begin, std::size_t end,
                            std::span<double> c) {
  const std::size_t n = c.size();
  const double cell = w.box.plan_area() * dz;
  const Bodies& b = w.bodies;
  for (std::size_t i = begin; i < end; ++i) {
    // Grains above the column are not in it (docs/MODEL.md: they settle in unmodelled water).
    if (rule == ConcentrationRule::centre_of_mass) {
      if (b.position[i].z < static_cast<double>(n) * dz) c[slab_of(b.position[i].z, dz, n)] += b.volume[i] / cell;
      continue;
    }
    double balls_volume = 0.0;
    for (std::uint32_t a = b.first_ball[i]; a < b.first_ball[i] + b.ball_count[i]; ++a) {
      const double r = w.balls.radius[a];
      balls_volume += 4.0 / 3.0 * std::numbers::pi * r * r * r;
    }
    const double scale = b.volume[i] / (balls_volume * cell);
    for (std::uint32_t a = b.first_ball[i]; a < b.first_ball[i] + b.ball_count[i]; ++a) {
      const double zc = w.balls.position[a].z, r = w.balls.radius[a];
      const std::size_t lo = slab_of(zc - r, dz, n), hi = slab_of(zc + r, dz, n);
      for (std::size_t k = lo; k <= hi; ++k) {
        // The bottom slab takes what lies below the base; what lies above the column is in none.
        const double below_top = (static_cast<double>(k) + 1.0) * dz;
        const double below_bottom = k == 0 ? zc - r : static_cast<double>(k) * dz;
        c[k] += scale * (sphere_volume_below(zc, r, below_top) - sphere_volume_below(zc, r, below_bottom));
      }
    }
  }
}

}  // namespace sheetflow
