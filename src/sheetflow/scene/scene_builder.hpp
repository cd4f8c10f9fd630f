// Turns a CaseSpec into a World (box, walls, fixed balls, generated or restored bodies) and a Simulation.
#pragma once

#include <memory>
#include <string>

#include "sheetflow/dynamics/time_step.hpp"
#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/io/case_spec.hpp"
#include "sheetflow/world/world.hpp"

namespace sheetflow {

// Builds the initial World. Throws std::invalid_argument naming the case key when the grains do not fit
// or overlap walls and fixed balls.
World build_world(const CaseSpec& spec);

struct EngineSetup {
  EngineOptions options;
  TimeStepChoice time_step;
  double lightest_pair_mass_kg = 0.0;
};

// Time step of a case with no mobile body (the fluid alone) unless [time] dt_s is given, s.
inline constexpr double kFluidOnlyDefaultDt_s = 1e-4;

// The forcing of a [fluid.free_stream] table; kind = "none" is still water (G = 0).
FreeStream make_free_stream(const FreeStreamSpec& f);

// Time step from the lightest body pair's contact duration (SPEC §3), skin from the smallest ball; a case
// with a fluid and no mobile body uses [time] dt_s or kFluidOnlyDefaultDt_s.
EngineSetup engine_setup(const CaseSpec& spec, const World& world);
// threads: OpenMP threads of the step (EngineOptions::threads).
std::unique_ptr<Simulation> make_simulation(const CaseSpec& spec, World world, EngineSetup* setup_out = nullptr,
                                            int threads = 1);

// Radius of the smallest ball centred on the body's CM that contains the body (m).
double bounding_radius(const class CompositeShape& shape);

}  // namespace sheetflow
