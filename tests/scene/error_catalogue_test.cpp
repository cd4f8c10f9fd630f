// docs/ERRORS.md, "Building the scene": every row, from a case file read as the command reads it, refused by
// build_world or make_simulation with the whole message the row documents.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "../io/temp_folder.hpp"
#include "../testing/scene.hpp"
#include "sheetflow/engine/state_check.hpp"
#include "sheetflow/io/case_reader.hpp"
#include "sheetflow/io/state_file.hpp"
#include "sheetflow/scene/scene_builder.hpp"
#include "sheetflow/shape/composite_shape.hpp"
#include "sheetflow/world/world_builder.hpp"

namespace sheetflow {
namespace {

using testing::read_text;
using testing::TempFolder;
using testing::write_text;

// What the run command does before it touches the output folder: read the case, build the world, start the
// engine. The std::invalid_argument message of the first refusal, or "<accepted>".
std::string scene_error(const std::string& case_text, const std::string& base_dir = ".") {
  const CaseSpec spec = read_case_text(case_text, "case.toml", base_dir);
  try {
    make_simulation(spec, build_world(spec));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<accepted>";
}

std::string domain(double lx, double ly, double height) {
  return "[domain]\nlength_x_m = " + std::to_string(lx) + "\nlength_y_m = " + std::to_string(ly) +
         "\nheight_m = " + std::to_string(height) + "\n";
}

struct Row {
  std::string text;
  std::string message;
};

void expect_rows(const std::vector<Row>& rows, const std::string& base_dir = ".") {
  for (const Row& r : rows) EXPECT_EQ(scene_error(r.text, base_dir), r.message) << "case file:\n" << r.text;
}

TEST(ErrorCatalogue, MoreGrainsThanFitAreRefusedNamingTheGroupCount) {
  expect_rows({
      {domain(0.006, 0.006, 0.01) + "[[grains]]\ncount = 5000\nshape = \"sphere\"\ndiameter_m = 0.001\n",
       "grains[0].count: 5000 bodies do not fit the lattice of the region: it holds 200 sites (5 x 5 x 8 at spacing "
       "0.00112222 m). Lower the count, raise grains[0].z_max_m or domain.height_m, or enlarge the domain."},
      {domain(0.005, 0.005, 0.005) +
           "[[grains]]\ncount = 400\nshape = \"sphere\"\ndiameter_m = 0.001\nplacement = \"random\"\n",
       "grains[0].count: could place only 74 of 400 bodies at random without overlap; lower the count, enlarge the "
       "region, or use placement = \"lattice\""},
  });
}

TEST(ErrorCatalogue, ADomainOrRegionTooSmallForOneGrainIsRefusedNamingTheLength) {
  const std::string sphere = "[[grains]]\ncount = 1\nshape = \"sphere\"\ndiameter_m = 0.001\n";
  expect_rows({
      {domain(0.0008, 0.01, 0.01) + sphere,
       "domain.length_x_m: the periodic length 0.0008 m is shorter than one grain of grains[0] (its lattice spacing "
       "is 0.00112222 m); enlarge the domain or use smaller grains"},
      {domain(0.01, 0.001, 0.01) + sphere,
       "domain.length_y_m: the periodic length 0.001 m is shorter than one grain of grains[0] (its lattice spacing "
       "is 0.00112222 m); enlarge the domain or use smaller grains"},
      {domain(0.01, 0.01, 0.01) + sphere + "z_min_m = 0.002\nz_max_m = 0.0025\n",
       "grains[0].z_max_m: the region is thinner than one grain"},
      {domain(0.01, 0.01, 0.01) + sphere + "placement = \"random\"\nz_min_m = 0.002\nz_max_m = 0.0025\n",
       "grains[0].z_max_m: the region is thinner than one grain"},
      // At random a grain wider than the box is placed, and overlaps its own periodic image: the neighbour
      // search refuses the length.
      {domain(0.0008, 0.01, 0.01) + sphere + "placement = \"random\"\n",
       "domain too small for the neighbour search: the periodic length in x (0.0008 m) must be at least 3 "
       "interaction ranges (3 x 0.001 m = largest ball diameter + skin). Enlarge the domain or use smaller grains."},
  });
}

TEST(ErrorCatalogue, ADomainTooSmallForTheCellListWithPeriodicImagesIsRefused) {
  const std::string sphere = "[[grains]]\ncount = 1\nshape = \"sphere\"\ndiameter_m = 0.001\nplacement = \"random\"\n";
  expect_rows({
      // Checked while building, with a vanishing skin.
      {domain(0.0025, 0.01, 0.01) + sphere,
       "domain too small for the neighbour search: the periodic length in x (0.0025 m) must be at least 3 "
       "interaction ranges (3 x 0.001 m = largest ball diameter + skin). Enlarge the domain or use smaller grains."},
      // Checked again when the engine starts, with the real skin (0.2 d).
      {domain(0.01, 0.0032, 0.01) + sphere,
       "domain too small for the neighbour search: the periodic length in y (0.0032 m) must be at least 3 "
       "interaction ranges (3 x 0.0012 m = largest ball diameter + skin). Enlarge the domain or use smaller grains."},
  });
}

TEST(ErrorCatalogue, GrainsStartingInsideAFixedBallOrAWallAreRefused) {
  // jitter = 0: the one grain sits at the centre of the first lattice site, (0.0006, 0.0006, 0.000505) m.
  const std::string grain = "[[grains]]\ncount = 1\nshape = \"sphere\"\ndiameter_m = 0.001\njitter = 0\n";
  expect_rows({
      {domain(0.006, 0.006, 0.01) + "[[fixed_balls]]\nposition_m = [0.0006, 0.0006, 0.000505]\nradius_m = 0.0005\n" +
           grain,
       "initial overlap between bodies 0 and 1 (by 0.001 m): grain groups overlap each other or the fixed balls; set "
       "the groups' z_min_m above the base and keep their regions apart"},
      {domain(0.006, 0.006, 0.01) +
           "[[walls]]\npoint_m = [0, 0, 0]\nnormal = [0, 0, 1]\n"
           "[[walls]]\npoint_m = [0, 0, 0.0015]\nnormal = [0, 0, 1]\n" +
           grain,
       "body 0 starts inside a wall (at z = 0.000505 m); raise its group's z_min_m"},
  });
}

TEST(ErrorCatalogue, ATimeStepAboveTheStabilityBoundIsRefusedNamingTimeDtS) {
  // 1 mm quartz spheres, k_n = 8000 N/m, e = 0.6: t_c = 2.97464e-05 s.
  expect_rows({
      {domain(0.006, 0.006, 0.01) +
           "[material]\nnormal_stiffness_N_per_m = 8000.0\nrestitution = 0.6\n"
           "[[grains]]\ncount = 12\nshape = \"sphere\"\ndiameter_m = 0.001\n[time]\ndt_s = 1e-4\n",
       "time.dt_s = 0.0001 s exceeds t_c/10 = 2.97464e-06 s (contact duration t_c = 2.97464e-05 s of the lightest "
       "body pair): the contacts would be unstable or badly resolved. Lower time.dt_s to at most 2.97464e-06 s, or "
       "remove it to use t_c/20, or lower the normal stiffness."},
  });
}

TEST(ErrorCatalogue, AFluidColumnThatDoesNotCoverTheBedIsRefusedNamingFluidSlabs) {
  // 200 spheres of 1 mm over 10 x 10 mm settle, at c = 0.6, to 1.75 mm; the column is 1 mm.
  expect_rows({
      {domain(0.01, 0.01, 0.02) + "[[grains]]\ncount = 200\nshape = \"sphere\"\ndiameter_m = 0.001\n"
                                  "[fluid]\nslabs = 1\nslab_thickness_m = 0.001\n",
       "fluid.slabs: the fluid column (1 slabs x 0.001 m = 0.001 m) does not cover the bed: its bodies would settle "
       "to about 0.00174533 m (solid volume over the footprint at fluid.packed_concentration = 0.6). Raise "
       "fluid.slabs to at least 3 (half a bed depth of clear water above it) or fluid.slab_thickness_m, or use fewer "
       "grains."},
  });
}

// A state file of two 1 mm spheres in a 6 x 6 x 10 mm box; the first `frozen` of them fixed.
std::string write_state(const TempFolder& tmp, bool frozen) {
  World w;
  w.box.hi = {0.006, 0.006, 0.01};
  for (const double x : {0.002, 0.004}) {
    BodyInit init;
    init.position = {x, 0.003, 0.0006};
    init.frozen = frozen;
    add_body(w, CompositeShape::sphere(0.0005), 2650.0, init);
  }
  const std::string path = tmp.file("final_state.csv");
  write_state_file(path, w);
  return path;
}

TEST(ErrorCatalogue, AnInitialStateOfAnotherBoxDamagedOrWithoutMobileBodiesIsRefused) {
  TempFolder tmp;
  const std::string base = tmp.path().string();
  const std::string from_state = "[initial_state]\nfile = \"final_state.csv\"\n";
  const std::string path = write_state(tmp, false);
  EXPECT_EQ(scene_error(domain(0.006, 0.006, 0.01) + from_state, base), "<accepted>");
  EXPECT_EQ(
      scene_error(domain(0.008, 0.006, 0.01) + from_state, base),
      "initial_state.file " + path + " was saved in a box of 0.006 x 0.006 x 0.01 m; set [domain] to the same size");
  // The second body's row cut to two values, as by a full disk.
  std::string text = read_text(path);
  const auto last = text.rfind('\n', text.size() - 2) + 1;
  text = text.substr(0, text.find(',', text.find(',', last) + 1)) + "\n";
  write_text(path, text);
  EXPECT_EQ(scene_error(domain(0.006, 0.006, 0.01) + from_state, base),
            "initial_state.file: " + path + ":7: expected 21 values, got 2");
  write_state(tmp, true);
  EXPECT_EQ(scene_error(domain(0.006, 0.006, 0.01) + from_state, base),
            "the case has no mobile body: nothing to simulate");
}

// ## Run-time guards (engine/state_check): two 1 mm spheres on a floor, `gap_m` apart, at step 0.
Simulation pair(double gap_m) {
  World w = testing::empty_world({0.0, 0.0, 0.0}, {0.01, 0.01, 0.01}, {0.0, 0.0, -9.81});
  w.walls.push_back({{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}});
  for (int k = 0; k < 2; ++k) {
    BodyInit b;
    b.position = {0.004 + k * (0.001 + gap_m), 0.005, 0.0005};
    add_body(w, CompositeShape::sphere(0.0005), 2650.0, b);
  }
  LinearSpringDashpotParams p;
  p.normal_stiffness = 1e4;
  Simulation s(std::move(w), ContactLaw{LinearSpringDashpot{p}}, EngineOptions{1e-6, 1e-4, {}});
  s.refresh_forces();
  return s;
}

TEST(ErrorCatalogue, AnUnsoundStateStopsTheRunNamingTheBodyTheStepAndWhatToChange) {
  const std::string at = " at step 0 (t = 0 s): ";
  Simulation s = pair(1e-5);
  s.world().bodies.velocity[1].y = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(find_unsound_state(s).value_or("<sound>"),
            "body 1 has a non-finite velocity" + at +
                "the time step is probably too large for the stiffness, or bodies started overlapping. Raise "
                "time.steps_per_contact or lower material.normal_stiffness_N_per_m (youngs_modulus_Pa with the Hertz law).");
  EXPECT_EQ(find_unsound_state(pair(-0.00025)).value_or("<sound>"),
            "a contact overlaps by 0.25 of a diameter" + at +
                "more than 0.2: the contacts are too soft for the impacts, or the time step too long. Raise "
                "material.normal_stiffness_N_per_m (youngs_modulus_Pa with the Hertz law) or time.steps_per_contact.");
  Simulation below = pair(1e-5);
  below.world().bodies.position[1].z = -0.0002;
  EXPECT_EQ(find_unsound_state(below).value_or("<sound>"),
            "body 1 is below the floor (z = -0.0002 m)" + at +
                "it went through the base: raise material.normal_stiffness_N_per_m (youngs_modulus_Pa with the Hertz law) or time.steps_per_contact.");
  Simulation above = pair(1e-5);
  above.world().bodies.position[1].z = 0.012;
  EXPECT_EQ(find_unsound_state(above).value_or("<sound>"),
            "body 1 is above the top of the box (z = 0.012 m)" + at +
                "it was thrown out (energy growing?): check the forcing and raise time.steps_per_contact.");
  Simulation fast = pair(1e-5);
  fast.world().bodies.velocity[0] = {150.0, 0.0, 0.0};
  EXPECT_EQ(find_unsound_state(fast).value_or("<sound>"),
            "body 0 moves at 150 m/s" + at +
                "faster than 100 m/s: the energy is blowing up. Raise time.steps_per_contact or lower "
                "material.normal_stiffness_N_per_m (youngs_modulus_Pa with the Hertz law).");
}

}  // namespace
}  // namespace sheetflow
