// Regressions found by the fuzz targets in scenario parsing.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spacs/plant/scenario.hpp"

namespace spacs::plant {
namespace {

// tests/fuzz/fuzz_scenario: a number beyond double's range made nlohmann throw
// out_of_range, which is not a parse_error and escaped as a crash.
TEST(PlantScenarioRegressionTest, NumberOutOfRangeIsABadFileNotACrash) {
  try {
    (void)parse_plant_scenario(R"({"name": "x", "dt_s": 1E999999})", "huge.json");
    FAIL() << "accepted an out-of-range number";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("huge.json: invalid JSON"));
  }
}

}  // namespace
}  // namespace spacs::plant
