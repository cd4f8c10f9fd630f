// The built-in default case: a few hundred beach-sand composites settling onto a rough base in a periodic box.
#pragma once

namespace sheetflow::app {

inline constexpr const char* kDefaultCaseToml = R"toml(# sheetflow built-in default case (print it with `sheetflow run --print-default`).
title = "300 beach-sand composites settling onto a rough fixed base"
seed = 1

[domain]
length_x_m = 0.010      # periodic
length_y_m = 0.010      # periodic
height_m = 0.04
gravity_m_per_s2 = [0.0, 0.0, -9.81]

[material]              # quartz, SPEC section 3
density_kg_per_m3 = 2650.0
normal_stiffness_N_per_m = 8000.0
restitution = 0.8
friction = 0.5

[contact]
hidden_cap_filter = true

[fixed_layer]           # rough base: one layer of fixed balls on the floor
ball_diameter_m = 0.0011
z_m = 0.00055

[[grains]]
count = 300
shape = "composite"
r2_over_r1 = 0.5
gamma2 = "0.625pi"      # the beach-sand grain of the paper
diameter_m = 0.0011     # volume-equivalent diameter (median)
size_distribution = "lognormal"
geometric_sd = 1.25
truncate_sigma = 2.0
placement = "random"   # random sequential addition, no overlap
z_min_m = 0.0013

[time]
duration_s = 0.35
steps_per_contact = 20

[output]
interval_s = 0.005
directory = "runs/default"
)toml";

}  // namespace sheetflow::app
