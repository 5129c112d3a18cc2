// Physical plausibility of the "platform" section (engine/project/platform_parser.cpp):
// geometries that assemble at home but cannot be a real machine, centres of
// mass outside their parts, masses outside physical ranges, and the default
// transverse inertia of a leg part. Issue 14, case 9.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "engine/project/project.hpp"
#include "tests/test_support.hpp"

namespace stewart {
namespace {

using json = nlohmann::json;
using test::errorOf;
using ::testing::HasSubstr;

using test::exampleDocument;

Project parsed(const json& document) {
  return parseProject(document, "projects/x.json", test::exampleProject("dlr_8dof.json").parent_path());
}

struct ImplausibleCase {
  const char* description;
  const char* file;
  std::function<void(json&)> mutate;
  const char* pointer;  // where the message must point
  const char* detail;   // and what it must say
};

void expectRefused(const std::vector<ImplausibleCase>& cases) {
  for (const ImplausibleCase& c : cases) {
    SCOPED_TRACE(c.description);
    json doc = exampleDocument(c.file);
    c.mutate(doc);
    const std::string message = errorOf([&] { parsed(doc); });
    EXPECT_THAT(message, HasSubstr(std::string("projects/x.json: ") + c.pointer + ": "));
    EXPECT_THAT(message, HasSubstr(c.detail));
  }
}

TEST(PlatformParser, ExampleProjectsArePlausible) {
  for (const char* file : {"dlr_8dof.json", "organ_breathing.json", "stewart_lift.json"}) {
    SCOPED_TRACE(file);
    EXPECT_NO_THROW(parsed(exampleDocument(file)));
  }
}

TEST(PlatformParser, Issue14Case09_PlatformBelowTheBaseIsRefused) {
  expectRefused({
      // The mirror image of home: every leg has its home length, inside the stroke.
      {"hexapod home below the base", "dlr_8dof.json", [](json& d) { d["platform"]["home"]["position"][2] = -1.5; },
       "/platform/home",
       "leg 1's platform joint is at z = -1.5 m at the home pose, not above its base joint (z = 0 m)"},
      {"platform joints hanging below the base", "dlr_8dof.json",
       [](json& d) { d["platform"]["geometry"]["platform_joint_height"] = -3.0; }, "/platform/home",
       "leg 1's platform joint is at z = -1.5 m at the home pose, not above its base joint"},
  });
}

TEST(PlatformParser, Issue14Case09_CoincidentJointsAreRefused) {
  expectRefused({
      {"pair angle of 0", "dlr_8dof.json", [](json& d) { d["platform"]["geometry"]["base_pair_angle_deg"] = 0.0; },
       "/platform/geometry", "leg 2's base joint"},
      {"six identical legs", "dlr_8dof.json",
       [](json& d) {
         json& g = d["platform"]["geometry"];
         g = {{"legs", json::array()}};
         for (int i = 0; i < 6; ++i) g["legs"].push_back({{"base", {1.2, 0.0, 0.0}}, {"platform", {0.9, 0.0, 0.0}}});
       },
       "/platform/geometry/legs/1/base", "is at the same point as leg 1's"},
      {"a practically zero platform radius", "stewart_lift.json",
       [](json& d) { d["platform"]["geometry"]["platform_radius"] = 1e-9; }, "/platform/geometry",
       "leg 2's platform joint"},
  });
}

TEST(PlatformParser, Issue14Case09_CentresOfMassOutsideTheirPartsAreRefused) {
  expectRefused({
      {"piston com 50 m along a 2.32 m leg", "dlr_8dof.json",
       [](json& d) { d["platform"]["masses"]["piston"]["com_distance"] = 50.0; },
       "/platform/masses/piston/com_distance", "beyond the part, which reaches at most 2.32 m from its joint"},
      {"crank com beyond the crank", "organ_breathing.json",
       [](json& d) { d["platform"]["masses"]["crank"]["com_distance"] = 0.5; }, "/platform/masses/crank/com_distance",
       "at most 0.03 m"},
      {"payload com 100 m away", "stewart_lift.json",
       [](json& d) {
         d["platform"]["masses"]["payload"]["com"] = {100.0, 0.0, 0.0};
       },
       "/platform/masses/payload/com", "far outside a platform of 0.25 m"},
  });
}

TEST(PlatformParser, Issue14Case09_MassesOutsidePhysicalRangesAreRefused) {
  expectRefused({
      {"a 1e308 kg platform", "dlr_8dof.json", [](json& d) { d["platform"]["masses"]["platform"]["mass"] = 1e308; },
       "/platform/masses/platform/mass", "expected a number in [0, 1000000] (kg)"},
      {"a 1e308 kg piston", "dlr_8dof.json", [](json& d) { d["platform"]["masses"]["piston"]["mass"] = 1e308; },
       "/platform/masses/piston/mass", "[0, 1000000] (kg)"},
      {"a 1e20 kg m^2 moment", "dlr_8dof.json",
       [](json& d) {
         d["platform"]["masses"]["platform"]["inertia"] = {1e20, 1e20, 1e20};
       },
       "/platform/masses/platform/inertia/0", "[0, 100000000] (kg m^2)"},
      {"a piston with mass but no inertia", "dlr_8dof.json",
       [](json& d) { d["platform"]["masses"]["piston"]["inertia"] = 0.0; }, "/platform/masses/piston/inertia",
       "a part with mass needs a transverse inertia for simulation"},
  });
}

TEST(PlatformParser, Issue14Case09_LegPartWithoutInertiaIsASlenderRod) {
  json doc = exampleDocument("dlr_8dof.json");
  doc["platform"]["masses"]["piston"].erase("inertia");
  const Model m = parsed(doc).model;
  // Half the home leg length of the 8-DOF example (1.969 m) as the piston's nominal length.
  const double half_leg = 0.5 * 1.9686;
  EXPECT_NEAR(m.leg_inertia[0].upper_inertia, 20.0 * half_leg * half_leg / 12.0, 0.01);
  EXPECT_DOUBLE_EQ(m.leg_inertia[0].lower_inertia, 8.0);  // given values are kept
}

}  // namespace
}  // namespace stewart
