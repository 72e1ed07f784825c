#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "talus/core/error.hpp"
#include "talus/io/case_reader.hpp"

namespace {

using talus::CaseError;
using talus::config::Case;
using talus::config::Kind;
using talus::io::parse_case_string;
using talus::io::read_case;
using talus::io::resolved_yaml;

// The schema example (docs/case-format.md), valid as it stands. Line numbers matter below.
const std::string kValid = R"(name: fluid2
dimension: 2
particle_spacing: 0.005
gravity: [0.0, -9.81]
domain:
  min: [-0.05, -0.05]
  max: [1.05, 0.70]
time:
  end: 2.0
  output_interval: 0.02
materials:
  - name: water
    kind: fluid
    density: 1000.0
    kinematic_viscosity: 1.0e-6
  - name: sand
    kind: solid
    density: 2650
    friction_coefficient: 0.4
  - name: tank
    kind: wall
geometry:
  tanks:
    - material: tank
      min: [0, 0]
      max: [1.0, 0.6]
  blocks:
    - material: water
      min: [0, 0]
      max: [0.15, 0.30]
    - material: sand
      min: [0.5, 0]
      max: [0.6, 0.1]
)";

// Replaces the first occurrence of `from` in kValid (the test fails if it is absent).
std::string edit(const std::string& from, const std::string& to, std::string text = kValid) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test bug: '" << from << "' not in the case";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The messages of the CaseError thrown for text (empty when it reads fine).
std::vector<std::string> errors(const std::string& text,
                                const std::vector<std::string>& overrides = {}) {
  try {
    parse_case_string(text, "case.yaml", overrides);
  } catch (const CaseError& e) {
    EXPECT_FALSE(e.messages().empty());
    return e.messages();
  }
  return {};
}

std::string all(const std::vector<std::string>& m) {
  std::string s;
  for (const auto& x : m) s += x + "\n";
  return s;
}

bool any_contains(const std::vector<std::string>& m, const std::string& part) {
  for (const auto& x : m) {
    if (x.find(part) != std::string::npos) return true;
  }
  return false;
}

#define EXPECT_ERROR(msgs, part) EXPECT_TRUE(any_contains(msgs, part)) << all(msgs)

TEST(CaseReader, ReadsTheSchemaExample) {
  const Case c = parse_case_string(kValid, "cases/fluid2.yaml");
  EXPECT_EQ(c.name, "fluid2");
  EXPECT_EQ(c.source_file, "cases/fluid2.yaml");
  EXPECT_EQ(c.dimension, 2);
  EXPECT_DOUBLE_EQ(c.l0, 0.005);
  EXPECT_DOUBLE_EQ(c.gravity[1], -9.81);
  EXPECT_DOUBLE_EQ(c.gravity[2], 0.0);
  EXPECT_DOUBLE_EQ(c.domain_max[1], 0.70);
  EXPECT_DOUBLE_EQ(c.end_time, 2.0);
  EXPECT_DOUBLE_EQ(c.output.interval, 0.02);
  EXPECT_FALSE(c.max_steps.has_value());
  ASSERT_EQ(c.materials.size(), 3u);
  EXPECT_EQ(c.materials[0].kind, Kind::Fluid);
  EXPECT_DOUBLE_EQ(c.materials[0].kinematic_viscosity, 1e-6);
  EXPECT_EQ(c.materials[1].kind, Kind::Solid);
  EXPECT_DOUBLE_EQ(c.materials[1].density, 2650.0);
  EXPECT_DOUBLE_EQ(c.materials[1].friction_coefficient, 0.4);
  EXPECT_EQ(c.materials[2].kind, Kind::Wall);
  EXPECT_DOUBLE_EQ(c.materials[2].density, 1000.0);  // wall default
  ASSERT_EQ(c.tanks.size(), 1u);
  EXPECT_EQ(c.tanks[0].wall_layers, 1);
  EXPECT_EQ(c.tanks[0].dummy_layers, 2);
  ASSERT_EQ(c.blocks.size(), 2u);
  EXPECT_EQ(c.blocks[1].material, "sand");
  EXPECT_DOUBLE_EQ(c.blocks[0].max[1], 0.30);
  EXPECT_EQ(c.numerics, talus::config::Numerics{});  // every numerics key defaulted
  EXPECT_TRUE(c.materials[1].friction_given);
  EXPECT_FALSE(c.materials[2].friction_given);   // the wall takes the solid's coefficient
  EXPECT_EQ(c.settle, talus::config::Settle{});  // off
}

TEST(CaseReader, NameDefaultsToFileStem) {
  const Case c = parse_case_string(edit("name: fluid2\n", ""), "cases/dam_break.yaml");
  EXPECT_EQ(c.name, "dam_break");
}

TEST(CaseReader, ScientificNotationIsANumber) {
  for (const std::string v : {"1e-6", "1.0e-6", "1E-6", "+1.0e-06", "0.000001"}) {
    const Case c = parse_case_string(edit("1.0e-6", v), "case.yaml");
    EXPECT_DOUBLE_EQ(c.materials[0].kinematic_viscosity, 1e-6) << v;
  }
  const Case c = parse_case_string(edit("density: 1000.0", "density: 1e3"), "case.yaml");
  EXPECT_DOUBLE_EQ(c.materials[0].density, 1000.0);
}

TEST(CaseReader, QuotedNumberIsAStringNotANumber) {
  const auto m = errors(edit("particle_spacing: 0.005", "particle_spacing: \"0.005\""));
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_EQ(m[0],
            "case.yaml:3: particle_spacing: found '\"0.005\"', expected a number (not a quoted "
            "string)");
}

TEST(CaseReader, MessageNamesFileLinePathFoundAndExpected) {
  const auto m = errors(edit("end: 2.0", "end: soon"));
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_EQ(m[0], "case.yaml:9: time.end: found 'soon', expected a number");
}

TEST(CaseReader, NonFiniteAndTrailingGarbageAreNotNumbers) {
  for (const std::string v : {".inf", "nan", "inf", "0.005m", "0x10", "5,0", "1e"}) {
    const auto m = errors(edit("particle_spacing: 0.005", "particle_spacing: " + v));
    EXPECT_ERROR(m, "particle_spacing: found '" + v + "', expected a number");
  }
}

TEST(CaseReader, UnknownKeySuggestsClosest) {
  const auto m = errors(kValid + "numerics:\n  courent: 0.1\n");
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_EQ(m[0],
            "case.yaml:35: numerics.courent: found 'courent' (unknown key), expected a key of "
            "numerics; did you mean 'courant'?");
}

TEST(CaseReader, UnknownKeyWithoutCloseMatchListsTheKnownKeys) {
  const auto m = errors(edit("  end: 2.0", "  end: 2.0\n  snapshot_count: 3"));
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_ERROR(m, "time.snapshot_count: found 'snapshot_count' (unknown key)");
  EXPECT_ERROR(m, "end, output_interval, max_steps, checkpoint_every");
  EXPECT_FALSE(any_contains(m, "did you mean"));
}

TEST(CaseReader, MisspelledSectionSuggestsIt) {
  const auto m = errors(kValid + "numeric:\n  courant: 0.1\n");
  EXPECT_ERROR(m,
               "numeric: found 'numeric' (unknown key), expected a key of the case; did you "
               "mean 'numerics'?");
}

TEST(CaseReader, ReportsAllErrorsAtOnce) {
  std::string t = edit("particle_spacing: 0.005", "particle_spacing: -1");   // range
  t = edit("output_interval: 0.02", "output_interval: 0.02\n  ennd: 3", t);  // unknown key
  t = edit("kind: solid", "kind: sollid", t);                                // bad word
  t = edit("max: [0.15, 0.30]", "max: [0.15]", t);                           // wrong length
  t += "numerics:\n  courant: 1.5\n  preconditioner: jacobi\n";              // range
  const auto m = errors(t);
  ASSERT_EQ(m.size(), 5u) << all(m);
  EXPECT_ERROR(m, "case.yaml:3: particle_spacing: found '-1', expected a number > 0 (m)");
  EXPECT_ERROR(m, "case.yaml:11: time.ennd: found 'ennd' (unknown key)");
  EXPECT_ERROR(m,
               "case.yaml:18: materials.1.kind: found 'sollid', expected one of fluid, "
               "solid, wall; did you mean 'solid'?");
  EXPECT_ERROR(m,
               "case.yaml:31: geometry.blocks.0.max: found '[0.15]', expected a list of 2 "
               "numbers");
  EXPECT_ERROR(m, "case.yaml:36: numerics.courant: found '1.5', expected a number in (0, 1]");
}

TEST(CaseReader, MessagesAreInFileOrder) {
  std::string t = edit("end: 2.0", "end: x");
  t = edit("particle_spacing: 0.005", "particle_spacing: y", t);
  const auto m = errors(t);
  ASSERT_EQ(m.size(), 2u) << all(m);
  EXPECT_NE(m[0].find("case.yaml:3:"), std::string::npos) << all(m);
  EXPECT_NE(m[1].find("case.yaml:9:"), std::string::npos) << all(m);
}

TEST(CaseReader, AnUnreadableValueCausesNoFollowOnErrors) {
  // Without particle_spacing the tank walls cannot be placed; that must not be a second error.
  const auto m = errors(edit("particle_spacing: 0.005", "particle_spacing: [0.005]"));
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_ERROR(m, "particle_spacing: found '[0.005]', expected a number");
}

TEST(CaseReader, MissingRequiredKeysAreReported) {
  std::string t = edit("dimension: 2\n", "");
  t = edit("  end: 2.0\n", "", t);
  t = edit("    density: 2650\n", "", t);
  const auto m = errors(t);
  ASSERT_EQ(m.size(), 3u) << all(m);
  EXPECT_ERROR(m, "case.yaml:1: dimension: found nothing, expected an integer (required)");
  EXPECT_ERROR(m, "case.yaml:7: time.end: found nothing, expected a number (s) (required)");
  EXPECT_ERROR(m, "materials.1.density: found nothing, expected a number (required)");
}

TEST(CaseReader, MissingSectionIsReported) {
  const auto at = kValid.find("time:");
  const std::string t = kValid.substr(0, at) + kValid.substr(kValid.find("materials:"));
  const auto m = errors(t);
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_ERROR(m, "time: found nothing, expected a map (required)");
}

TEST(CaseReader, VectorsHaveExactlyDimensionComponents) {
  auto m = errors(edit("min: [-0.05, -0.05]", "min: [-0.05, -0.05, 0]"));
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_ERROR(m,
               "case.yaml:6: domain.min: found '[-0.05, -0.05, 0]', expected a list of 2 "
               "numbers (dimension 2)");
  m = errors(edit("gravity: [0.0, -9.81]", "gravity: -9.81"));
  EXPECT_ERROR(m, "gravity: found '-9.81', expected a list of 2 numbers");
  m = errors(edit("gravity: [0.0, -9.81]", "gravity: [0.0, down]"));
  EXPECT_ERROR(m, "gravity: found '[0.0, down]', expected a list of 2 numbers");
}

TEST(CaseReader, ListWhereMapExpectedAndScalarWhereListExpected) {
  auto m = errors(edit("domain:\n  min: [-0.05, -0.05]\n  max: [1.05, 0.70]",
                       "domain: [[-0.05, -0.05], [1.05, 0.70]]"));
  EXPECT_ERROR(m, "domain: found '[[-0.05, -0.05], [1.05, 0.70]]', expected a map");
  m = errors(edit("  tanks:\n", "  tanks: tank\n  old_tanks:\n"));
  EXPECT_ERROR(m, "geometry.tanks: found 'tank', expected a list of tanks");
}

TEST(CaseReader, IntegerKeysRejectFractions) {
  const auto m = errors(edit("max: [1.0, 0.6]", "max: [1.0, 0.6]\n      wall_layers: 1.5"));
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_ERROR(m, "geometry.tanks.0.wall_layers: found '1.5', expected an integer");
}

TEST(CaseReader, BooleansAreTrueOrFalseOnly) {
  auto m = errors(kValid + "numerics:\n  wall_row_flux: yes\n");
  EXPECT_ERROR(m, "numerics.wall_row_flux: found 'yes', expected true or false");
  const Case c = parse_case_string(kValid + "numerics:\n  wall_row_flux: false\n", "case.yaml");
  EXPECT_FALSE(c.numerics.wall_row_flux);
}

TEST(CaseReader, UnknownWordListsTheValidOnes) {
  const auto m = errors(kValid + "numerics:\n  preconditioner: ilu\n");
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_EQ(m[0],
            "case.yaml:35: numerics.preconditioner: found 'ilu', expected one of jacobi, "
            "incomplete-cholesky, modified-incomplete-cholesky, amg, auto");
}

TEST(CaseReader, ReadsEveryNumericsWord) {
  const Case c = parse_case_string(kValid + R"(numerics:
  source_term: density
  source_density: predicted
  compressibility_rhs: none
  pressure_gradient: standard
  preconditioner: amg
  dt_fixed: 2.0e-4
)",
                                   "case.yaml");
  using namespace talus::config;
  EXPECT_EQ(c.numerics.source, SourceTerm::Density);
  EXPECT_EQ(c.numerics.density_at, DensityAt::Predicted);
  EXPECT_EQ(c.numerics.compressibility_rhs, CompressibilityRhs::None);
  EXPECT_EQ(c.numerics.gradient, Gradient::Standard);
  EXPECT_EQ(c.numerics.preconditioner, Preconditioner::Amg);
  ASSERT_TRUE(c.numerics.dt_fixed.has_value());
  EXPECT_DOUBLE_EQ(*c.numerics.dt_fixed, 2e-4);
}

TEST(CaseReader, DimensionMustBe2Or3) {
  const auto m = errors(edit("dimension: 2", "dimension: 4"));
  EXPECT_ERROR(m, "case.yaml:2: dimension: found '4', expected 2 or 3");
}

TEST(CaseReader, ThreeDimensionalDefaultGravityPointsDownZ) {
  std::string t = R"(dimension: 3
particle_spacing: 0.01
domain: {min: [0, 0, 0], max: [1, 1, 1]}
time: {end: 1, output_interval: 0.1}
materials: [{name: water, kind: fluid, density: 1000, kinematic_viscosity: 1e-6}]
geometry:
  blocks: [{material: water, min: [0, 0, 0], max: [0.5, 0.5, 0.5]}]
)";
  const Case c = parse_case_string(t, "cube.yaml");
  EXPECT_DOUBLE_EQ(c.gravity[0], 0.0);
  EXPECT_DOUBLE_EQ(c.gravity[1], 0.0);
  EXPECT_DOUBLE_EQ(c.gravity[2], -9.81);
  EXPECT_DOUBLE_EQ(c.blocks[0].max[2], 0.5);
}

TEST(CaseReader, FluidWithFrictionIsTheWrongKindOfKey) {
  const auto m = errors(edit("    kinematic_viscosity: 1.0e-6",
                             "    kinematic_viscosity: 1.0e-6\n    friction_coefficient: 0.3"));
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_EQ(m[0],
            "case.yaml:16: materials.0.friction_coefficient: found '0.3', expected no such key "
            "for a fluid material (only solid and wall materials take it)");
}

TEST(CaseReader, SolidWithViscosityIsTheWrongKindOfKey) {
  const auto m = errors(edit("    friction_coefficient: 0.4",
                             "    friction_coefficient: 0.4\n    dynamic_viscosity: 1"));
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_ERROR(m,
               "materials.1.dynamic_viscosity: found '1', expected no such key for a solid "
               "material (only fluid materials take it)");
}

TEST(CaseReader, DynamicViscosityIsConvertedByDensity) {
  const Case c = parse_case_string(edit("density: 1000.0\n    kinematic_viscosity: 1.0e-6",
                                        "density: 998.0\n    dynamic_viscosity: 1.0e-3"),
                                   "case.yaml");
  EXPECT_DOUBLE_EQ(c.materials[0].kinematic_viscosity, 1.0e-3 / 998.0);
}

TEST(CaseReader, FluidNeedsExactlyOneViscosity) {
  auto m = errors(edit("    kinematic_viscosity: 1.0e-6",
                       "    kinematic_viscosity: 1.0e-6\n    dynamic_viscosity: 1.0e-3"));
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_ERROR(m,
               "materials.0.dynamic_viscosity: found '1.0e-3', expected only one of "
               "kinematic_viscosity and dynamic_viscosity (both given)");
  m = errors(edit("    kinematic_viscosity: 1.0e-6\n", ""));
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_ERROR(m,
               "materials.0.kinematic_viscosity: found nothing, expected a number (or "
               "dynamic_viscosity) for a fluid material (required)");
}

TEST(CaseReader, FrictionAngleIsConvertedToItsTangent) {
  const Case c =
      parse_case_string(edit("friction_coefficient: 0.4", "friction_angle_deg: 30"), "case.yaml");
  EXPECT_NEAR(c.materials[1].friction_coefficient, std::tan(std::numbers::pi / 6.0), 1e-15);
  const auto m = errors(edit("friction_coefficient: 0.4", "friction_angle_deg: 90"));
  EXPECT_ERROR(m, "materials.1.friction_angle_deg: found '90', expected a number in [0, 90)");
}

TEST(CaseReader, SolidNeedsAFrictionAndWallDefaultsToNone) {
  const auto m = errors(edit("    friction_coefficient: 0.4\n", ""));
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_ERROR(m, "materials.1.friction_coefficient: found nothing");
  const Case c = parse_case_string(kValid, "case.yaml");
  EXPECT_DOUBLE_EQ(c.materials[2].friction_coefficient, 0.0);
}

TEST(CaseReader, MaterialRangesAreChecked) {
  std::string t = edit("density: 1000.0", "density: 0");
  t = edit("friction_coefficient: 0.4", "friction_coefficient: -0.1", t);
  t = edit("kinematic_viscosity: 1.0e-6", "kinematic_viscosity: -1.0e-6", t);
  const auto m = errors(t);
  ASSERT_EQ(m.size(), 3u) << all(m);
  EXPECT_ERROR(m, "case.yaml:14: materials.0.density: found '0', expected a number > 0");
  EXPECT_ERROR(m,
               "case.yaml:15: materials.0.kinematic_viscosity: found '-1e-06', expected a "
               "number >= 0");
  EXPECT_ERROR(m,
               "case.yaml:19: materials.1.friction_coefficient: found '-0.1', expected a "
               "number >= 0");
}

TEST(CaseReader, MaterialNamesAreUnique) {
  const auto m = errors(edit("name: sand", "name: water"));
  EXPECT_ERROR(m,
               "case.yaml:16: materials.1.name: found 'water', expected a name not already "
               "used (materials.0 is 'water')");
}

TEST(CaseReader, UnknownMaterialNameSuggestsClosest) {
  const auto m = errors(edit("- material: water", "- material: watr"));
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_EQ(m[0],
            "case.yaml:28: geometry.blocks.0.material: found 'watr', expected the name of a "
            "material (water, sand, tank); did you mean 'water'?");
}

TEST(CaseReader, BlockMaterialMustMoveAndTankMaterialMustBeAWall) {
  std::string t = edit("- material: water", "- material: tank");
  t = edit("- material: tank\n      min: [0, 0]\n      max: [1.0, 0.6]",
           "- material: sand\n      min: [0, 0]\n      max: [1.0, 0.6]", t);
  const auto m = errors(t);
  ASSERT_EQ(m.size(), 2u) << all(m);
  EXPECT_ERROR(m,
               "geometry.blocks.0.material: found 'tank', expected a fluid or solid material "
               "('tank' is a wall material)");
  EXPECT_ERROR(m,
               "geometry.tanks.0.material: found 'sand', expected a wall material ('sand' is "
               "a solid material)");
}

TEST(CaseReader, BlockMustLieInsideTheDomain) {
  const auto m = errors(edit("max: [0.6, 0.1]", "max: [0.6, 0.8]"));
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_ERROR(m,
               "case.yaml:31: geometry.blocks.1: found 'min [0.5, 0], max [0.6, 0.8]', "
               "expected a block inside the domain (min [-0.05, -0.05], max [1.05, 0.7])");
}

TEST(CaseReader, BlocksMayTouchButNotOverlap) {
  // Touching faces are fine ...
  EXPECT_TRUE(errors(edit("min: [0.5, 0]", "min: [0.15, 0]")).empty());
  // ... a positive-volume intersection is not.
  const auto m = errors(edit("min: [0.5, 0]", "min: [0.1, 0]"));
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_ERROR(m,
               "geometry.blocks.1: found 'min [0.1, 0], max [0.6, 0.1]', expected no overlap "
               "with geometry.blocks.0 (min [0, 0], max [0.15, 0.3])");
}

TEST(CaseReader, MinimumsMustBeBelowMaximums) {
  std::string t = edit("max: [0.6, 0.1]", "max: [0.4, 0.1]");
  t = edit("max: [1.0, 0.6]", "max: [1.0, 0.0]", t);
  t = edit("max: [1.05, 0.70]", "max: [-1, 0.70]", t);
  const auto m = errors(t);
  ASSERT_EQ(m.size(), 3u) << all(m);
  EXPECT_ERROR(m,
               "domain.max: found '[-1, 0.7]', expected every component greater than "
               "domain.min [-0.05, -0.05]");
  EXPECT_ERROR(m,
               "geometry.blocks.1.max: found '[0.4, 0.1]', expected every component greater "
               "than min [0.5, 0]");
  EXPECT_ERROR(m,
               "geometry.tanks.0.max: found '[1, 0]', expected every component greater than "
               "min [0, 0]");
}

TEST(CaseReader, TankWallsMustCoverTheInfluenceRadius) {
  auto m = errors(edit("max: [1.0, 0.6]", "max: [1.0, 0.6]\n      dummy_layers: 1"));
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_ERROR(m,
               "geometry.tanks.0.dummy_layers: found 'wall_layers 1 + dummy_layers 1 = 2', "
               "expected at least 3 layers in all");
  // re = 2.0 needs only 2 layers.
  EXPECT_TRUE(errors(edit("max: [1.0, 0.6]", "max: [1.0, 0.6]\n      dummy_layers: 1") +
                     "numerics:\n  influence_radius: 2.0\n")
                  .empty());
  m = errors(
      edit("max: [1.0, 0.6]", "max: [1.0, 0.6]\n      wall_layers: 0\n      dummy_layers: 3"));
  EXPECT_ERROR(m, "geometry.tanks.0.wall_layers: found '0', expected an integer >= 1");
}

TEST(CaseReader, TankWallsMustLieInsideTheDomain) {
  // 3 layers of 0.005 below y = 0 reach -0.015; the domain starts at -0.01. The open top
  // (y = 0.6) is not grown, so a domain top at 0.6 is fine.
  std::string t = edit("min: [-0.05, -0.05]", "min: [-0.05, -0.01]");
  t = edit("max: [1.05, 0.70]", "max: [1.05, 0.6]", t);
  const auto m = errors(t);
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_ERROR(m,
               "case.yaml:24: geometry.tanks.0: found 'outer boundary min [-0.015, -0.015], "
               "max [1.015, 0.6]', expected a tank whose walls");
}

TEST(CaseReader, TimeAndOutputIntervalAreChecked) {
  auto m = errors(edit("output_interval: 0.02", "output_interval: 3"));
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_ERROR(m, "time.output_interval: found '3', expected a number <= time.end (2 s)");
  m = errors(edit("end: 2.0", "end: 0\n  max_steps: 0"));
  EXPECT_ERROR(m, "time.end: found '0', expected a number > 0 (s)");
  EXPECT_ERROR(m, "time.max_steps: found '0', expected an integer >= 1");
  const Case c = parse_case_string(edit("end: 2.0", "end: 2.0\n  max_steps: 100"), "case.yaml");
  EXPECT_EQ(c.max_steps, 100);
  EXPECT_FALSE(c.output.checkpoint_every.has_value());
}

TEST(CaseReader, NumericsRangesAreChecked) {
  const auto m = errors(kValid + R"(numerics:
  influence_radius: 1.0
  neighbor_reuse_weight: 0.02
  source_gamma: -0.1
  compressibility: -1
  pmin_weight: 1.5
  gradient_floor: 1.2
  surface_beta: 0
  surface_beta_count: 1.6
  stabilising_viscosity: -1
  collision_distance: 1
  restitution: 2
  collision_separation: 1.5
  courant: 0
  viscous_number: 0.6
  dt_max: 1.0e-7
  dt_min: 1.0e-7
  dt_fixed: 1.0e-8
  ppe_tolerance: 1
  ppe_max_iterations: 0
)");
  EXPECT_EQ(m.size(), 18u) << all(m);
  for (const std::string key :
       {"influence_radius", "neighbor_reuse_weight", "source_gamma", "compressibility",
        "pmin_weight", "gradient_floor", "surface_beta", "surface_beta_count",
        "stabilising_viscosity", "collision_distance", "restitution", "collision_separation",
        "courant", "viscous_number", "dt_min", "dt_fixed", "ppe_tolerance", "ppe_max_iterations"}) {
    EXPECT_ERROR(m, "numerics." + key + ": found");
  }
  EXPECT_ERROR(m, "numerics.dt_min: found '1e-07', expected a number < numerics.dt_max");
}

TEST(CaseReader, AtLeastOneBlockAndOneMaterial) {
  auto m = errors(edit("  blocks:", "  old_blocks:"));
  EXPECT_ERROR(m, "geometry.blocks: found '[]', expected a list of at least one block");
  m = errors(
      "dimension: 2\nparticle_spacing: 0.01\ndomain: {min: [0, 0], max: [1, 1]}\n"
      "time: {end: 1, output_interval: 0.1}\nmaterials: []\ngeometry: {}\n");
  EXPECT_ERROR(m, "materials: found '[]', expected a list of at least one material");
}

TEST(CaseReader, DuplicateKeyIsAnError) {
  const auto m = errors(edit("dimension: 2", "dimension: 2\ndimension: 3"));
  EXPECT_ERROR(m, "case.yaml:3: dimension: found 'dimension' again, expected each key once");
}

TEST(CaseReader, YamlSyntaxErrorNamesFileAndLine) {
  const auto m = errors(edit("  end: 2.0", "  end: [2.0"));
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_TRUE(std::regex_search(m[0], std::regex("^case\\.yaml:[0-9]+: YAML syntax error")))
      << m[0];
}

TEST(CaseReader, EmptyDocumentIsReported) {
  const auto m = errors("");
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_ERROR(m, "case.yaml:1: (case): found nothing, expected a map of case keys");
}

TEST(CaseReader, MalformedTextIsNotReadAsAnEmptyCase) {
  // yaml-cpp reads this as an empty document; the reader must not call it "nothing".
  const auto m = errors(", 0]\n" + kValid);
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_EQ(m[0],
            "case.yaml:1: (case): found ', 0]', expected a map of case keys (dimension, "
            "particle_spacing, ...); is this YAML?");
}

TEST(CaseReader, OneDocumentPerFile) {
  EXPECT_TRUE(errors("--- # the case\n" + kValid).empty());
  const auto m = errors(kValid + "---\ndimension: 3\n");
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_EQ(m[0],
            "case.yaml:34: found a second YAML document ('---'), expected one case per "
            "file");
}

TEST(CaseReader, ExplicitStringTagIsNotANumber) {
  const auto m = errors(edit("end: 2.0", "end: !!str 2.0"));
  EXPECT_ERROR(m, "time.end: found '2.0', expected a number");
}

TEST(CaseReader, NoHintForAWordThatIsNotATypo) {
  const auto m = errors(kValid + "a: 1\n");
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_FALSE(any_contains(m, "did you mean")) << all(m);
  EXPECT_ERROR(m,
               "a: found 'a' (unknown key), expected a key of the case (name, dimension, "
               "particle_spacing, gravity, domain, time, materials, geometry, numerics, "
               "settle)");
}

TEST(CaseReader, MissingFileIsACaseError) {
  try {
    read_case("/nonexistent/dir/no_case.yaml");
    FAIL() << "no CaseError";
  } catch (const CaseError& e) {
    ASSERT_EQ(e.messages().size(), 1u);
    EXPECT_EQ(e.messages()[0],
              "/nonexistent/dir/no_case.yaml: cannot read the case file: no such "
              "file");
  }
}

TEST(CaseReader, ReadCaseKeepsThePathGiven) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("talus_case_reader_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "tank_test.yaml").string();
  std::ofstream(path) << edit("name: fluid2\n", "");
  const Case c = read_case(path, {"time.end=3"});
  EXPECT_EQ(c.source_file, path);
  EXPECT_EQ(c.name, "tank_test");
  EXPECT_DOUBLE_EQ(c.end_time, 3.0);
  std::ofstream(path) << edit("end: 2.0", "end: never");
  try {
    read_case(path);
    FAIL() << "no CaseError";
  } catch (const CaseError& e) {
    EXPECT_ERROR(e.messages(), path + ":9: time.end: found 'never'");
  }
  std::filesystem::remove_all(dir);
}

TEST(CaseReader, OverrideByMaterialName) {
  const Case c = parse_case_string(
      kValid, "case.yaml",
      {"materials.water.kinematic_viscosity=1e-3", "materials.sand.density=2500"});
  EXPECT_DOUBLE_EQ(c.materials[0].kinematic_viscosity, 1e-3);
  EXPECT_DOUBLE_EQ(c.materials[1].density, 2500.0);
}

TEST(CaseReader, OverrideByIndexWithFlowValue) {
  const Case c = parse_case_string(kValid, "case.yaml",
                                   {"blocks.0.min=[0.01, 0.02]", "geometry.blocks.1.max=[0.7,0.2]",
                                    "materials.1.friction_coefficient=0.5"});
  EXPECT_DOUBLE_EQ(c.blocks[0].min[0], 0.01);
  EXPECT_DOUBLE_EQ(c.blocks[0].min[1], 0.02);
  EXPECT_DOUBLE_EQ(c.blocks[1].max[0], 0.7);
  EXPECT_DOUBLE_EQ(c.materials[1].friction_coefficient, 0.5);
}

TEST(CaseReader, OverrideCreatesMissingSections) {
  const Case c = parse_case_string(kValid, "case.yaml",
                                   {"numerics.courant=0.1", "numerics.preconditioner=jacobi",
                                    "time.max_steps=5", "numerics.dt_fixed=1e-4"});
  EXPECT_DOUBLE_EQ(c.numerics.courant, 0.1);
  EXPECT_EQ(c.max_steps, 5);
  ASSERT_TRUE(c.numerics.dt_fixed.has_value());
  EXPECT_DOUBLE_EQ(*c.numerics.dt_fixed, 1e-4);
}

TEST(CaseReader, OverrideErrorsPointAtTheSetArgument) {
  const auto m = errors(kValid, {"numerics.courant=0.1", "numerics.courant=2",
                                 "numerics.courrant=0.1", "materials.watter.density=1"});
  ASSERT_EQ(m.size(), 3u) << all(m);
  EXPECT_EQ(m[0], "--set:2: numerics.courant: found '2', expected a number in (0, 1]");
  EXPECT_ERROR(m,
               "--set:3: numerics.courrant: found 'courrant' (unknown key), expected a key of "
               "numerics; did you mean 'courant'?");
  EXPECT_ERROR(m,
               "--set:4: materials.watter: found 'watter', expected an index 0..2 or the name "
               "of an item of materials (water, sand, tank); did you mean 'water'?");
}

TEST(CaseReader, OverrideWinsOverTheFileAndIsCheckedLikeIt) {
  const auto m = errors(kValid, {"dimension=3"});
  // Every 2-component vector of the file is now the wrong length.
  EXPECT_ERROR(m,
               "case.yaml:6: domain.min: found '[-0.05, -0.05]', expected a list of 3 "
               "numbers");
  EXPECT_ERROR(m, "case.yaml:4: gravity:");
}

TEST(CaseReader, MalformedOverridesAreReported) {
  const auto m = errors(kValid, {"courant", "numerics..courant=1", "name.first=x",
                                 "blocks.7.min=[0,0]", "numerics.courant=[0.1"});
  ASSERT_EQ(m.size(), 5u) << all(m);
  EXPECT_EQ(m[0], "--set:1: found 'courant', expected key.path=value (e.g. numerics.courant=0.1)");
  EXPECT_ERROR(m, "--set:2: found 'numerics..courant=1', expected key.path=value");
  EXPECT_ERROR(m, "--set:3: name: found 'fluid2', expected a map or list to set 'name.first' in");
  EXPECT_ERROR(m,
               "--set:4: geometry.blocks.7: found '7', expected an index 0..1 of "
               "geometry.blocks (or 2 to add an item)");
  EXPECT_ERROR(m, "--set:5: numerics.courant: found '[0.1', expected a YAML value");
}

TEST(CaseReader, OverrideCanAppendAListItem) {
  const Case c = parse_case_string(kValid, "case.yaml",
                                   {"blocks.2={material: water, min: [0.7, 0], max: [0.8, 0.1]}"});
  ASSERT_EQ(c.blocks.size(), 3u);
  EXPECT_DOUBLE_EQ(c.blocks[2].max[0], 0.8);
}

Case round_trip(const Case& c) {
  return parse_case_string(resolved_yaml(c), c.source_file);
}

TEST(CaseReader, ResolvedYamlRoundTrips) {
  const Case a = parse_case_string(kValid, "case.yaml");
  EXPECT_EQ(round_trip(a), a) << resolved_yaml(a);

  // Non-default everything, awkward doubles, optional keys set, dynamic viscosity and angle.
  const Case b = parse_case_string(
      edit("friction_coefficient: 0.4", "friction_angle_deg: 33.3",
           edit("kinematic_viscosity: 1.0e-6", "dynamic_viscosity: 0.0011")) +
          "numerics:\n  source_term: density\n  dt_fixed: 3.3e-5\n  courant: 0.1234567890123\n"
          "  preconditioner: incomplete-cholesky\n  wall_row_flux: false\n",
      "case.yaml",
      {R"(name="tank: \"odd\" name")", "time.max_steps=12",
       "particle_spacing=0.0033333333333333335"});
  EXPECT_EQ(round_trip(b), b) << resolved_yaml(b);
  EXPECT_EQ(b.name, "tank: \"odd\" name");

  const Case d3 = parse_case_string(R"(dimension: 3
particle_spacing: 0.01
gravity: [0.1, 0.2, -9.7]
domain: {min: [0, 0, -0.1], max: [1, 1, 1]}
time: {end: 1, output_interval: 0.1}
materials: [{name: water, kind: fluid, density: 1000, kinematic_viscosity: 1e-6}]
geometry:
  blocks: [{material: water, min: [0, 0, 0], max: [0.5, 0.5, 0.5]}]
)",
                                    "cube.yaml");
  EXPECT_EQ(round_trip(d3), d3) << resolved_yaml(d3);
}

// A gate: a wall block with a motion is read, printed in the resolved case and read back.
TEST(CaseReader, GateMotionIsReadAndRoundTrips) {
  const Case g = parse_case_string(R"(dimension: 2
particle_spacing: 0.01
domain: {min: [-0.05, -0.05], max: [1, 1]}
time: {end: 1, output_interval: 0.1}
materials:
  - {name: soil, kind: solid, density: 1000, friction_coefficient: 0.4}
  - {name: gate, kind: wall, friction_coefficient: 0}
geometry:
  blocks:
    - {material: soil, min: [0, 0], max: [0.1, 0.1]}
    - material: gate
      min: [0.1, 0]
      max: [0.13, 0.12]
      motion: {velocity: [0, 0.05], start: 0.25, stop: 2}
)",
                                   "gate.yaml");
  ASSERT_EQ(g.blocks.size(), 2u);
  EXPECT_FALSE(g.blocks[0].motion.enabled);
  const auto& m = g.blocks[1].motion;
  EXPECT_TRUE(m.enabled);
  EXPECT_DOUBLE_EQ(m.velocity[1], 0.05);
  EXPECT_DOUBLE_EQ(m.start, 0.25);
  EXPECT_DOUBLE_EQ(m.stop, 2.0);
  EXPECT_EQ(round_trip(g), g) << resolved_yaml(g);
}

TEST(CaseReader, ResolvedYamlFillsEveryDefault) {
  const std::string y = resolved_yaml(parse_case_string(kValid, "case.yaml"));
  for (const std::string line : {"name: fluid2\n",
                                 "gravity: [0, -9.81]\n",
                                 "    density: 1000\n",
                                 "      wall_layers: 1\n",
                                 "      dummy_layers: 2\n",
                                 "  influence_radius: 2.1\n",
                                 "  source_term: mixed\n",
                                 "  source_density: step-start\n",
                                 "  compressibility: 1e-09\n",
                                 "  compressibility_rhs: previous-pressure\n",
                                 "  pressure_gradient: corrected\n",
                                 "  courant: 0.2\n",
                                 "  ppe_max_iterations: 2000\n",
                                 "    friction_coefficient: 0.4\n",
                                 "  friction:\n",
                                 "    strip: hat\n",
                                 "    strip_half_width: 0.65\n",
                                 "    inertia: true\n",
                                 "    stage: corrected\n",
                                 "    iterations: 20\n",
                                 "    pair_load: isotropic\n",
                                 "    contact_distance: 1.5\n",
                                 "    lateral_load: 0.7\n"}) {
    EXPECT_NE(y.find(line), std::string::npos) << "missing '" << line << "' in\n" << y;
  }
  EXPECT_EQ(y.find("dt_fixed"), std::string::npos) << y;  // unset optional, no default
  EXPECT_EQ(y.find("max_steps"), std::string::npos) << y;
  EXPECT_EQ(y.find("checkpoint_every"), std::string::npos) << y;
  for (const std::string line : {"  on_ppe_failure: stop\n", "  on_courant_violation: stop\n",
                                 "  on_lost_particles: stop\n"})
    EXPECT_NE(y.find(line), std::string::npos) << "missing '" << line << "' in\n" << y;
  // A wall without a friction key uses the solid's coefficient: no default to write.
  EXPECT_NE(y.find("  - name: tank\n    kind: wall\n    density: 1000\ngeometry:\n"),
            std::string::npos)
      << y;
  EXPECT_EQ(y.find("settle"), std::string::npos) << y;  // absent = off
}

// ---------------------------------------------------------------------------------------------
// numerics.friction, settle and the wall friction.

TEST(CaseReader, ReadsEveryFrictionKey) {
  const Case c = parse_case_string(kValid + R"(numerics:
  friction:
    strip: sharp
    strip_half_width: 0.5
    inertia: false
    stage: predicted-without-gravity
    iterations: 7
    pair_load: average
    contact_distance: 1.2
)",
                                   "case.yaml");
  using namespace talus::config;
  EXPECT_EQ(c.numerics.friction.strip, Strip::Sharp);
  EXPECT_DOUBLE_EQ(c.numerics.friction.strip_half_width, 0.5);
  EXPECT_FALSE(c.numerics.friction.inertia);
  EXPECT_EQ(c.numerics.friction.stage, FrictionStage::PredictedWithoutGravity);
  EXPECT_EQ(c.numerics.friction.iterations, 7);
  EXPECT_EQ(c.numerics.friction.pair_load, PairLoad::Average);
  EXPECT_DOUBLE_EQ(c.numerics.friction.contact_distance, 1.2);
  // Everything else in numerics keeps its default.
  Numerics expected;
  expected.friction = c.numerics.friction;
  EXPECT_EQ(c.numerics, expected);
}

TEST(CaseReader, FrictionWordsListTheValidOnes) {
  auto m = errors(kValid + "numerics:\n  friction:\n    strip: hatt\n");
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_EQ(m[0],
            "case.yaml:36: numerics.friction.strip: found 'hatt', expected one of hat, sharp; "
            "did you mean 'hat'?");
  m = errors(kValid + "numerics:\n  friction:\n    stage: corrector\n");
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_ERROR(m,
               "case.yaml:36: numerics.friction.stage: found 'corrector', expected one of "
               "predicted, predicted-without-gravity");
  m = errors(kValid + "numerics:\n  friction:\n    pair_load: lower\n");
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_ERROR(m, "numerics.friction.pair_load: found 'lower', expected one of upper, average");
  m = errors(kValid + "numerics:\n  friction:\n    inertia: yes\n");
  EXPECT_ERROR(m, "numerics.friction.inertia: found 'yes', expected true or false");
  m = errors(kValid + "numerics:\n  friction: hat\n");
  EXPECT_ERROR(m, "case.yaml:35: numerics.friction: found 'hat', expected a map");
}

TEST(CaseReader, UnknownFrictionAndSettleKeysAreReported) {
  auto m = errors(kValid + "numerics:\n  friction:\n    iteration: 5\n");
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_EQ(m[0],
            "case.yaml:36: numerics.friction.iteration: found 'iteration' (unknown key), "
            "expected a key of numerics.friction; did you mean 'iterations'?");
  m = errors(kValid + "settle:\n  speed_limit: 1e-3\n");
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_EQ(m[0],
            "case.yaml:35: settle.speed_limit: found 'speed_limit' (unknown key), expected a "
            "key of settle (max_speed, hold)");
  m = errors(kValid + "setle:\n  hold: 0.2\n");
  EXPECT_ERROR(m,
               "setle: found 'setle' (unknown key), expected a key of the case; did you mean "
               "'settle'?");
}

TEST(CaseReader, FrictionRangesAreChecked) {
  auto m = errors(kValid + "numerics:\n  friction:\n    strip_half_width: 0\n    iterations: 0\n");
  ASSERT_EQ(m.size(), 2u) << all(m);
  EXPECT_ERROR(m,
               "case.yaml:36: numerics.friction.strip_half_width: found '0', expected a number "
               "in (0, 2] (times l0)");
  EXPECT_ERROR(m,
               "case.yaml:37: numerics.friction.iterations: found '0', expected an integer in "
               "[1, 1000]");
  m = errors(kValid + "numerics:\n  friction:\n    strip_half_width: 2.5\n    iterations: 1001\n");
  ASSERT_EQ(m.size(), 2u) << all(m);
  EXPECT_ERROR(m, "numerics.friction.strip_half_width: found '2.5', expected a number in (0, 2]");
  EXPECT_ERROR(m, "numerics.friction.iterations: found '1001', expected an integer in [1, 1000]");
  m = errors(kValid + "numerics:\n  friction:\n    strip_half_width: -0.1\n    iterations: 2.5\n");
  ASSERT_EQ(m.size(), 2u) << all(m);
  EXPECT_ERROR(m, "numerics.friction.strip_half_width: found '-0.1', expected a number in (0, 2]");
  EXPECT_ERROR(m, "numerics.friction.iterations: found '2.5', expected an integer");
  // The bounds themselves are allowed.
  EXPECT_TRUE(
      errors(kValid + "numerics:\n  friction:\n    strip_half_width: 2\n    iterations: 1\n")
          .empty());
  EXPECT_TRUE(errors(kValid + "numerics:\n  friction:\n    iterations: 1000\n").empty());
  // lateral_load: a ratio in [0, 1], and not with the loads that have no side-by-side load
  // (nothing silently unused).
  for (const char* k : {"-0.1", "1.5"}) {
    m = errors(kValid + "numerics:\n  friction:\n    lateral_load: " + k + "\n");
    ASSERT_EQ(m.size(), 1u) << all(m);
    EXPECT_ERROR(m, std::string("case.yaml:36: numerics.friction.lateral_load: found '") + k +
                        "', expected a number in [0, 1]");
  }
  m = errors(kValid + "numerics:\n  friction:\n    pair_load: upper\n    lateral_load: 0.5\n");
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_ERROR(m,
               "case.yaml:37: numerics.friction.lateral_load: found '0.5', expected no "
               "lateral_load with pair_load upper or average");
  EXPECT_TRUE(
      errors(kValid + "numerics:\n  friction:\n    pair_load: pressure\n    lateral_load: 0\n")
          .empty());
  for (const char* k : {"0", "1"})
    EXPECT_TRUE(errors(kValid + "numerics:\n  friction:\n    lateral_load: " + k + "\n").empty())
        << k;
  EXPECT_DOUBLE_EQ(
      parse_case_string(kValid + "numerics:\n  friction:\n    lateral_load: 0.25\n", "case.yaml")
          .numerics.friction.lateral_load,
      0.25);
}

TEST(CaseReader, SettleIsOnWhenPresentAndTakesItsDefaults) {
  Case c = parse_case_string(kValid, "case.yaml");
  EXPECT_FALSE(c.settle.enabled);
  for (const std::string section : {"settle:\n", "settle: {}\n"}) {
    c = parse_case_string(kValid + section, "case.yaml");
    EXPECT_TRUE(c.settle.enabled) << section;
    EXPECT_DOUBLE_EQ(c.settle.max_speed, 1e-3) << section;
    EXPECT_DOUBLE_EQ(c.settle.hold, 0.5) << section;
  }
  c = parse_case_string(kValid + "settle:\n  max_speed: 2e-4\n  hold: 2.0\n", "case.yaml");
  EXPECT_TRUE(c.settle.enabled);
  EXPECT_DOUBLE_EQ(c.settle.max_speed, 2e-4);
  EXPECT_DOUBLE_EQ(c.settle.hold, 2.0);  // = time.end: allowed
  c = parse_case_string(kValid, "case.yaml", {"settle.max_speed=5e-3"});
  EXPECT_TRUE(c.settle.enabled);
  EXPECT_DOUBLE_EQ(c.settle.max_speed, 5e-3);
}

TEST(CaseReader, SettleRangesAreChecked) {
  auto m = errors(kValid + "settle:\n  max_speed: 0\n  hold: 0\n");
  ASSERT_EQ(m.size(), 2u) << all(m);
  EXPECT_ERROR(m, "case.yaml:35: settle.max_speed: found '0', expected a number > 0 (m/s)");
  EXPECT_ERROR(m, "case.yaml:36: settle.hold: found '0', expected a number > 0 (s)");
  m = errors(kValid + "settle:\n  max_speed: -1e-3\n  hold: 2.5\n");
  ASSERT_EQ(m.size(), 2u) << all(m);
  EXPECT_ERROR(m, "settle.max_speed: found '-0.001', expected a number > 0 (m/s)");
  EXPECT_ERROR(m, "case.yaml:36: settle.hold: found '2.5', expected a number <= time.end (2 s)");
  // The default hold is checked against a short run only when settle is on ...
  const std::string short_run =
      edit("end: 2.0\n  output_interval: 0.02", "end: 0.3\n  output_interval: 0.02");
  EXPECT_TRUE(errors(short_run).empty());
  m = errors(short_run + "settle: {max_speed: 1e-3}\n");
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_ERROR(m, "case.yaml:34: settle.hold: found '0.5', expected a number <= time.end (0.3 s)");
  // ... and a settle that is not a map is one error, without follow-ons.
  m = errors(short_run + "settle: 5\n");
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_ERROR(m, "case.yaml:34: settle: found '5', expected a map");
  // An unreadable time.end does not make the hold "too long".
  m = errors(edit("end: 2.0", "end: soon") + "settle: {hold: 1.5}\n");
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_ERROR(m, "time.end: found 'soon'");
}

TEST(CaseReader, WallFrictionGivenRoundTrips) {
  // Not given: the wall uses the solid's coefficient, and the resolved case says nothing.
  const Case none = parse_case_string(kValid, "case.yaml");
  EXPECT_FALSE(none.materials[2].friction_given);
  EXPECT_EQ(round_trip(none), none);
  EXPECT_FALSE(round_trip(none).materials[2].friction_given);

  // Given, even as 0 (a frictionless wall) or as an angle: written, and read back as given.
  for (const std::string key :
       {"friction_coefficient: 0", "friction_coefficient: 0.25", "friction_angle_deg: 12.5"}) {
    const Case c = parse_case_string(edit("    kind: wall\n", "    kind: wall\n    " + key + "\n"),
                                     "case.yaml");
    EXPECT_TRUE(c.materials[2].friction_given) << key;
    const std::string y = resolved_yaml(c);
    EXPECT_NE(y.find("    kind: wall\n    density: 1000\n    friction_coefficient: "),
              std::string::npos)
        << y;
    const Case back = round_trip(c);
    EXPECT_EQ(back, c) << y;
    EXPECT_TRUE(back.materials[2].friction_given) << y;
    EXPECT_DOUBLE_EQ(back.materials[2].friction_coefficient, c.materials[2].friction_coefficient);
  }
  // A fluid never has one.
  EXPECT_FALSE(none.materials[0].friction_given);
}

TEST(CaseReader, FrictionAndSettleRoundTrip) {
  const Case c = parse_case_string(kValid + R"(numerics:
  friction:
    strip: sharp
    strip_half_width: 0.3333333333333333
    inertia: false
    stage: predicted-without-gravity
    iterations: 999
    pair_load: average
settle:
  max_speed: 1.2345678901234e-4
  hold: 0.7
)",
                                   "case.yaml");
  EXPECT_EQ(round_trip(c), c) << resolved_yaml(c);
  // pair_load average has no lateral_load to write.
  EXPECT_EQ(resolved_yaml(c).find("lateral_load"), std::string::npos) << resolved_yaml(c);
  // An empty settle section round-trips as on, with its defaults written out.
  const Case s = parse_case_string(kValid + "settle:\n", "case.yaml");
  const std::string y = resolved_yaml(s);
  EXPECT_NE(y.find("settle:\n  max_speed: 0.001\n  hold: 0.5\n"), std::string::npos) << y;
  EXPECT_EQ(round_trip(s), s) << y;
}

TEST(CaseReader, FrictionAndSettleOverrides) {
  const Case c = parse_case_string(
      kValid, "case.yaml",
      {"numerics.friction.strip=sharp", "numerics.friction.iterations=3", "settle.hold=1"});
  EXPECT_EQ(c.numerics.friction.strip, talus::config::Strip::Sharp);
  EXPECT_EQ(c.numerics.friction.iterations, 3);
  EXPECT_TRUE(c.settle.enabled);
  EXPECT_DOUBLE_EQ(c.settle.hold, 1.0);
  const auto m = errors(kValid, {"numerics.friction.stage=gravity", "settle.hold=3"});
  ASSERT_EQ(m.size(), 2u) << all(m);
  EXPECT_ERROR(m,
               "--set:1: numerics.friction.stage: found 'gravity', expected one of predicted, "
               "predicted-without-gravity");
  EXPECT_ERROR(m, "--set:2: settle.hold: found '3', expected a number <= time.end (2 s)");
}

// Found under UBSan (fuzz target build): the sum wall_layers + dummy_layers overflowed int, and
// the layers a huge influence radius needs overflowed the cast to int.
TEST(CaseReader, HugeLayerCountsAndRadiusDoNotOverflow) {
  auto m = errors(edit("max: [1.0, 0.6]", "max: [1.0, 0.6]\n      wall_layers: 2147483647"));
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_ERROR(m, "(2147483649 layers of particle_spacing outside min and max");
  m = errors(edit("max: [1.0, 0.6]", "max: [1.0, 0.6]\n      dummy_layers: 2147483647"));
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_ERROR(m, "(2147483648 layers of particle_spacing outside min and max");
  m = errors(kValid + "numerics:\n  influence_radius: 1e300\n");
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_ERROR(m,
               "geometry.tanks.0.dummy_layers: found 'wall_layers 1 + dummy_layers 2 = 3', "
               "expected at least 1e+300 layers in all");
}

TEST(CaseReader, ComputedBoundsAreShownRounded) {
  // 0.8 + 3 * 0.005 is 0.8150000000000001 in doubles; the message shows 0.815.
  const auto m = errors(
      edit("max: [1.0, 0.6]", "max: [0.8, 0.6]", edit("max: [1.05, 0.70]", "max: [0.81, 0.70]")));
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_ERROR(m, "found 'outer boundary min [-0.015, -0.015], max [0.815, 0.6]'");
}

// docs/case-format.md is kept in step with the reader: its complete example reads without
// errors, and every key the reader knows is documented.
std::string read_docs() {
  std::ifstream in(std::string(TALUS_SOURCE_DIR) + "/docs/case-format.md");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(CaseReader, DocsExampleReads) {
  const std::string doc = read_docs();
  const auto head = doc.find("## Complete example");
  ASSERT_NE(head, std::string::npos);
  const auto start = doc.find("```yaml\n", head);
  ASSERT_NE(start, std::string::npos);
  const auto end = doc.find("```", start + 8);
  ASSERT_NE(end, std::string::npos);
  const std::string example = doc.substr(start + 8, end - start - 8);
  EXPECT_TRUE(errors(example).empty()) << all(errors(example));
}

// Every word of every enumerated key is listed in that key's row of the docs (the words come
// from the reader's own "expected one of ..." message, so a word added to the reader must be
// added to the docs).
TEST(CaseReader, DocsListEveryWord) {
  const std::string doc = read_docs();
  for (const std::string key :
       {"materials.1.kind", "numerics.source_term", "numerics.source_density",
        "numerics.compressibility_rhs", "numerics.pressure_gradient", "numerics.preconditioner",
        "numerics.friction.strip", "numerics.friction.stage", "numerics.friction.pair_load",
        "numerics.on_ppe_failure", "numerics.on_courant_violation", "numerics.on_lost_particles"}) {
    const std::string leaf = key.substr(key.rfind('.') + 1);
    const auto row_at = doc.find("\n| `" + leaf + "` | word |");
    ASSERT_NE(row_at, std::string::npos) << "docs/case-format.md has no row for " << key;
    const std::string row = doc.substr(row_at + 1, doc.find('\n', row_at + 1) - row_at - 1);

    const auto m = errors(kValid, {key + "=zzz"});
    ASSERT_FALSE(m.empty()) << key;
    const std::string head = "--set:1: " + key + ": found 'zzz', expected one of ";
    ASSERT_EQ(m[0].rfind(head, 0), 0u) << all(m);
    std::string list = m[0].substr(head.size());
    list = list.substr(0, list.find(';'));
    std::istringstream words(list);
    std::string w;
    int n = 0;
    while (std::getline(words, w, ',')) {
      w.erase(0, w.find_first_not_of(' '));
      EXPECT_NE(row.find("`" + w + "`"), std::string::npos)
          << "the row of " << key << " in docs/case-format.md lacks the word `" << w << "`";
      ++n;
    }
    EXPECT_GE(n, 2) << key << ": " << m[0];
  }
}

TEST(CaseReader, DocsDescribeEveryKey) {
  const std::string doc = read_docs();
  Case c =
      parse_case_string(kValid, "case.yaml",
                        {"time.max_steps=3", "time.checkpoint_every=10", "numerics.dt_fixed=1e-4",
                         "settle.hold=0.5", "materials.tank.friction_coefficient=0.1"});
  std::istringstream y(resolved_yaml(c));
  std::vector<std::string> keys = {"dynamic_viscosity", "friction_angle_deg"};
  std::string line;
  const std::regex key_re("^[ -]*([a-z_]+):");
  std::smatch mt;
  while (std::getline(y, line)) {
    if (std::regex_search(line, mt, key_re)) keys.push_back(mt[1]);
  }
  EXPECT_GT(keys.size(), 40u);
  for (const auto& k : keys) {
    EXPECT_NE(doc.find("`" + k + "`"), std::string::npos)
        << "docs/case-format.md lacks `" << k << "`";
  }
}

TEST(CaseReader, CheckpointEveryIsAPositiveStepCount) {
  const Case c =
      parse_case_string(edit("end: 2.0", "end: 2.0\n  checkpoint_every: 250"), "case.yaml");
  EXPECT_EQ(c.output.checkpoint_every, 250);
  EXPECT_NE(resolved_yaml(c).find("\n  checkpoint_every: 250\n"), std::string::npos)
      << resolved_yaml(c);
  EXPECT_EQ(round_trip(c), c);
  auto m = errors(edit("end: 2.0", "end: 2.0\n  checkpoint_every: 0"));
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_ERROR(m, "time.checkpoint_every: found '0', expected an integer >= 1 (steps)");
  m = errors(edit("end: 2.0", "end: 2.0\n  checkpoint_every: 0.5"));
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_ERROR(m, "time.checkpoint_every: found '0.5'");
}

}  // namespace
