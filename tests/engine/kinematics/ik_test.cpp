#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <string>

#include "engine/kinematics/kinematics.hpp"
#include "tests/engine/test_models.hpp"

namespace stewart {
namespace {

using test::deg;
using Kind = LimitViolation::Kind;

std::vector<LimitViolation> ofKind(const IkResult& r, Kind k) {
  std::vector<LimitViolation> out;
  for (const auto& v : r.violations)
    if (v.kind == k) out.push_back(v);
  return out;
}

Mat3 referenceRotationOf(const Pose& p) {
  return (Eigen::AngleAxisd(p[kYaw], Vec3::UnitZ()) * Eigen::AngleAxisd(p[kPitch], Vec3::UnitY()) *
          Eigen::AngleAxisd(p[kRoll], Vec3::UnitX()))
      .toRotationMatrix();
}

std::set<int> indicesOf(const std::vector<LimitViolation>& v) {
  std::set<int> s;
  for (const auto& x : v) s.insert(x.index);
  return s;
}

TEST(TestModels, AreConsistentAndHomeIsWithinLimits) {
  for (const Model& m : test::allFamilies()) {
    SCOPED_TRACE(m.name);
    EXPECT_NO_THROW(checkModelConsistency(m));
    const IkResult r = inverseKinematics(m, m.home);
    EXPECT_TRUE(r.reachable);
    for (const auto& v : r.violations) ADD_FAILURE() << "home violation: " << v.describe();
    EXPECT_TRUE(r.withinLimits());
    EXPECT_EQ(r.actuators.size(), m.legCount());
  }
}

TEST(Ik, HexapodLegLengthsEqualIndependentComputation) {
  for (const Model& m : {test::regularHexapod(), test::irregularHexapod()}) {
    std::mt19937_64 rng(21);
    for (int k = 0; k < 300; ++k) {
      const Pose pose = test::randomPoseNearHome(m, rng, 1.5);
      const IkResult r = inverseKinematics(m, pose);
      ASSERT_TRUE(r.reachable);
      const Mat3 R = referenceRotationOf(pose);
      for (int i = 0; i < 6; ++i) {
        const double expected = (pose.head<3>() + R * m.legs[i].platform - m.legs[i].base).norm();
        EXPECT_NEAR(r.actuators[i], expected, 1e-12) << m.name << " leg " << i;
      }
      VecN q;
      ASSERT_TRUE(actuatorCoordinates(m, pose, q));
      EXPECT_LT((q - r.actuators).cwiseAbs().maxCoeff(), 1e-15);
    }
  }
}

TEST(Ik, HomeLegLengthOfRegularHexapod) {
  // Base joint at 1.2 m / -10 deg, platform joint at 0.9 m / -50 deg, 2 m apart in z.
  const Model m = test::regularHexapod();
  const double horizontal2 = 1.44 + 0.81 - 2 * 1.2 * 0.9 * std::cos(deg(40));
  const IkResult r = inverseKinematics(m, m.home);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(r.actuators[i], std::sqrt(4.0 + horizontal2), 1e-12);
}

TEST(Ik, RotaryCrankAnglesCloseTheLegs) {
  for (const Model& m : {test::rss6(), test::lift()}) {
    std::mt19937_64 rng(33);
    int checked = 0;
    for (int k = 0; k < 400; ++k) {
      const Pose pose = test::randomPoseNearHome(m, rng, 1.5);
      const IkResult r = inverseKinematics(m, pose);
      if (!r.reachable) continue;
      ++checked;
      const Mat3 R = rotationOf(pose);
      const std::vector<double> expected = test::rotaryAngles(m, pose);
      for (int i = 0; i < m.legCount(); ++i) {
        const Leg& leg = m.legs[i];
        const Vec3 P = pose.head<3>() + R * leg.platform;
        EXPECT_NEAR((P - crankTip(leg, r.actuators[i])).norm(), leg.rod_length, 1e-12) << m.name << " leg " << i;
        // Same branch as the model's assembly branch.
        EXPECT_NEAR(wrapAngle(r.actuators[i] - expected[i]), 0.0, 1e-10) << m.name << " leg " << i;
      }
    }
    EXPECT_GT(checked, 200) << m.name;
  }
}

TEST(Ik, Rss6HomeCrankAnglesAre30Degrees) {
  const Model m = test::rss6();
  const IkResult r = inverseKinematics(m, m.home);
  ASSERT_TRUE(r.reachable);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(r.actuators[i], deg(30), 1e-12) << "leg " << i;
}

TEST(Ik, LiftHomeArmAngles) {
  const Model m = test::lift();
  const IkResult r = inverseKinematics(m, m.home);
  ASSERT_TRUE(r.reachable);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.actuators[i], deg(test::kLiftHomeArmDeg), 1e-12) << "leg " << i;
}

TEST(Ik, StrokeViolationsOnTheRightLegs) {
  const Model m = test::regularHexapod();
  // A large sideways move plus heave lengthens some legs beyond 2.6 m and
  // shortens others below 1.6 m.
  for (const Pose& pose : {makePose(0.9, 0.0, 2.3, 0, 0, 0), makePose(0.0, -0.8, 1.45, 0, 0, 0.2),
                           makePose(0, 0, 2.7, 0, 0, 0), makePose(0, 0, 1.2, 0, 0, 0)}) {
    SCOPED_TRACE(::testing::Message() << "pose " << pose.transpose());
    const IkResult r = inverseKinematics(m, pose);
    ASSERT_TRUE(r.reachable);
    EXPECT_FALSE(r.withinLimits());
    const std::vector<double> len = test::prismaticLengths(m, pose);
    std::set<int> expected;
    for (int i = 0; i < 6; ++i)
      if (len[i] > 2.6 || len[i] < 1.6) expected.insert(i);
    ASSERT_FALSE(expected.empty()) << "test pose does not violate the stroke: " << len[0] << " " << len[1] << " "
                                   << len[2] << " " << len[3] << " " << len[4] << " " << len[5];
    const auto stroke = ofKind(r, Kind::Stroke);
    EXPECT_EQ(indicesOf(stroke), expected) << pose.transpose();
    EXPECT_EQ(stroke.size(), expected.size());
    for (const auto& v : stroke) {
      EXPECT_NEAR(v.value, len[v.index], 1e-12);
      EXPECT_DOUBLE_EQ(v.limit, len[v.index] > 2.6 ? 2.6 : 1.6);
      const std::string text = v.describe();
      EXPECT_NE(text.find("leg " + std::to_string(v.index + 1)), std::string::npos) << text;
    }
  }
}

TEST(Ik, HexapodConeAnglesMatchDefinition) {
  // Cone angle = angle between the leg (base joint -> platform joint) and the
  // joint's neutral axis (base frame for the lower joint, platform frame for the upper).
  const Model m = test::irregularHexapod();
  std::mt19937_64 rng(5);
  for (int k = 0; k < 100; ++k) {
    const Pose pose = test::randomPoseNearHome(m, rng, 2.0);
    VecN q, lower, upper;
    ASSERT_TRUE(actuatorCoordinates(m, pose, q));
    jointConeAngles(m, pose, q, lower, upper);
    ASSERT_EQ(lower.size(), 6);
    ASSERT_EQ(upper.size(), 6);
    const Mat3 R = rotationOf(pose);
    for (int i = 0; i < 6; ++i) {
      const Vec3 dir = (pose.head<3>() + R * m.legs[i].platform - m.legs[i].base).normalized();
      const double lo = std::acos(std::clamp(dir.dot(m.legs[i].lower_joint_axis), -1.0, 1.0));
      const double up = std::acos(std::clamp((R.transpose() * dir).dot(m.legs[i].upper_joint_axis), -1.0, 1.0));
      EXPECT_NEAR(lower[i], lo, 1e-9) << "leg " << i;
      EXPECT_NEAR(upper[i], up, 1e-9) << "leg " << i;
    }
  }
  VecN q, lower, upper;
  ASSERT_TRUE(actuatorCoordinates(m, m.home, q));
  jointConeAngles(m, m.home, q, lower, upper);
  EXPECT_LT(lower.cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT(upper.cwiseAbs().maxCoeff(), 1e-7);
}

TEST(Ik, RotaryConeAnglesMatchDefinition) {
  // Rod = crank tip -> platform joint. Lower joint axis in the crank frame
  // (u, v, u x v) turned with the crank by q (the ball housing rides on the
  // crank); upper joint axis in the platform frame.
  for (const Model& m : {test::rss6(), test::lift()}) {
    std::mt19937_64 rng(8);
    int checked = 0;
    for (int k = 0; k < 100; ++k) {
      const Pose pose = k == 0 ? m.home : test::randomPoseNearHome(m, rng);
      VecN q, lower, upper;
      if (!actuatorCoordinates(m, pose, q)) continue;
      ++checked;
      jointConeAngles(m, pose, q, lower, upper);
      const Mat3 R = rotationOf(pose);
      for (int i = 0; i < m.legCount(); ++i) {
        const Leg& leg = m.legs[i];
        const Vec3 rod = (pose.head<3>() + R * leg.platform - crankTip(leg, q[i])).normalized();
        const double lo =
            std::acos(std::clamp((test::crankFrame(leg, q[i]).transpose() * rod).dot(leg.lower_joint_axis), -1.0, 1.0));
        const double up = std::acos(std::clamp((R.transpose() * rod).dot(leg.upper_joint_axis), -1.0, 1.0));
        EXPECT_NEAR(lower[i], lo, 1e-7) << m.name << " leg " << i << " pose " << pose.transpose();
        EXPECT_NEAR(upper[i], up, 1e-7) << m.name << " leg " << i << " pose " << pose.transpose();
        if (k == 0) {
          EXPECT_LT(lower[i], 1e-7);
          EXPECT_LT(upper[i], 1e-7);
        }
      }
    }
    EXPECT_GT(checked, 50);
  }
}

TEST(Ik, LargeRotationReportsConeViolations) {
  const Model m = test::regularHexapod();
  // Tilt by 50 deg: the upper joints turn with the platform beyond 45 deg.
  const Pose pose = makePose(0, 0, 2.0, deg(50), 0, 0);
  const IkResult r = inverseKinematics(m, pose);
  ASSERT_TRUE(r.reachable);
  const auto upper = ofKind(r, Kind::UpperCone);
  const auto lower = ofKind(r, Kind::LowerCone);
  EXPECT_FALSE(upper.empty());
  VecN q, lo, up;
  ASSERT_TRUE(actuatorCoordinates(m, pose, q));
  jointConeAngles(m, pose, q, lo, up);
  std::set<int> exp_up, exp_lo;
  for (int i = 0; i < 6; ++i) {
    if (up[i] > deg(45)) exp_up.insert(i);
    if (lo[i] > deg(45)) exp_lo.insert(i);
  }
  EXPECT_FALSE(exp_up.empty());
  EXPECT_EQ(indicesOf(upper), exp_up);
  EXPECT_EQ(indicesOf(lower), exp_lo);
  for (const auto& v : upper) {
    EXPECT_NEAR(v.value, up[v.index], 1e-12);
    EXPECT_NEAR(v.limit, deg(45), 1e-15);
    EXPECT_GT(v.value, v.limit);
    EXPECT_NE(v.describe().find("leg " + std::to_string(v.index + 1)), std::string::npos) << v.describe();
  }
  EXPECT_FALSE(r.withinLimits());
  // Rotary cone limits too: rss6 tilted hard.
  const Model s = test::rss6();
  bool found = false;
  for (double a = 0; a < deg(60) && !found; a += deg(1)) {
    const IkResult rr = inverseKinematics(s, makePose(0, 0, 0.125, a, 0, 0));
    if (!rr.reachable) break;
    if (!ofKind(rr, Kind::LowerCone).empty() || !ofKind(rr, Kind::UpperCone).empty()) found = true;
  }
  EXPECT_TRUE(found) << "no cone violation on the rss6 before it became unreachable";
}

TEST(Ik, UnreachableRotaryPose) {
  for (const Model& m : {test::rss6(), test::lift()}) {
    // Far above the platform's reach: no rod can close.
    Pose pose = m.home;
    pose[kZ] += 1.0;
    const IkResult r = inverseKinematics(m, pose);
    EXPECT_FALSE(r.reachable) << m.name;
    EXPECT_FALSE(r.withinLimits());
    const auto un = ofKind(r, Kind::Unreachable);
    EXPECT_EQ(static_cast<int>(un.size()), m.legCount()) << m.name;
    for (int i = 0; i < m.legCount(); ++i) EXPECT_TRUE(std::isnan(r.actuators[i])) << m.name << " leg " << i;
    for (const auto& v : un)
      EXPECT_NE(v.describe().find("leg " + std::to_string(v.index + 1)), std::string::npos) << v.describe();
    VecN q;
    EXPECT_FALSE(actuatorCoordinates(m, pose, q));
  }
  // Only some legs unreachable: shift the rss6 sideways far enough for one side only.
  const Model m = test::rss6();
  const Pose pose = makePose(0.09, 0, 0.125, 0, 0, 0);
  const std::vector<double> expected = test::rotaryAngles(m, pose);
  std::set<int> bad;
  for (int i = 0; i < 6; ++i)
    if (std::isnan(expected[i])) bad.insert(i);
  ASSERT_FALSE(bad.empty());
  ASSERT_LT(bad.size(), 6u);
  const IkResult r = inverseKinematics(m, pose);
  EXPECT_FALSE(r.reachable);
  EXPECT_EQ(indicesOf(ofKind(r, Kind::Unreachable)), bad);
  for (int i = 0; i < 6; ++i) {
    if (bad.count(i))
      EXPECT_TRUE(std::isnan(r.actuators[i]));
    else
      EXPECT_NEAR(wrapAngle(r.actuators[i] - expected[i]), 0.0, 1e-10);
  }
}

TEST(Ik, RotaryActuatorAngleRange) {
  const Model m = test::rss6();
  // Moving the platform down drives every crank down towards -60 deg.
  bool found = false;
  for (double z = 0.125; z > 0.0 && !found; z -= 0.001) {
    const Pose pose = makePose(0, 0, z, 0, 0, 0);
    const IkResult r = inverseKinematics(m, pose);
    if (!r.reachable) break;
    const auto ang = ofKind(r, Kind::ActuatorAngle);
    if (ang.empty()) continue;
    found = true;
    for (const auto& v : ang) {
      EXPECT_NEAR(v.value, r.actuators[v.index], 1e-12);
      EXPECT_LT(v.value, deg(-60));
      EXPECT_NEAR(v.limit, deg(-60), 1e-15);
    }
  }
  EXPECT_TRUE(found);
}

TEST(Ik, LiftFixedCoordinates) {
  const Model m = test::lift();
  struct Case {
    int coordinate;
    double value;
  };
  for (const Case& c : {Case{kX, 0.01}, Case{kY, -0.02}, Case{kYaw, 0.05}}) {
    Pose pose = m.home;
    pose[c.coordinate] = c.value;
    const IkResult r = inverseKinematics(m, pose);
    const auto fixed = ofKind(r, Kind::FixedCoordinate);
    ASSERT_EQ(fixed.size(), 1u) << "coordinate " << c.coordinate;
    EXPECT_EQ(fixed[0].index, c.coordinate);
    EXPECT_DOUBLE_EQ(fixed[0].value, c.value);
    EXPECT_DOUBLE_EQ(fixed[0].limit, 0.0);
    EXPECT_FALSE(r.withinLimits());
    EXPECT_FALSE(fixed[0].describe().empty());
  }
  // Free coordinates of the lift never report FixedCoordinate.
  const IkResult ok = inverseKinematics(m, makePose(0, 0, m.home[kZ] + 0.05, 0.03, -0.04, 0));
  EXPECT_TRUE(ofKind(ok, Kind::FixedCoordinate).empty());
  EXPECT_TRUE(ok.withinLimits());
  // The hexapod has no fixed coordinates.
  const Model h = test::regularHexapod();
  const IkResult hr = inverseKinematics(h, makePose(0.05, -0.05, 2.0, 0.02, 0.03, 0.1));
  EXPECT_TRUE(ofKind(hr, Kind::FixedCoordinate).empty());
  EXPECT_TRUE(hr.withinLimits());
}

// A coordinate the lift cannot move must be zero to rounding, not to a
// millimetre: a micron (or a microradian) off is reported, round-off is not.
TEST(Ik, Issue14Case12_FixedCoordinatesAreCheckedToRoundingNotToAMillimetre) {
  const Model m = test::lift();
  for (const int coordinate : {kX, kY, kYaw}) {
    for (const double value : {1e-6, -1e-6, 1e-9, 1e-4}) {
      Pose pose = m.home;
      pose[coordinate] = value;
      const auto fixed = ofKind(inverseKinematics(m, pose), Kind::FixedCoordinate);
      ASSERT_EQ(fixed.size(), 1u) << "coordinate " << coordinate << " = " << value;
      EXPECT_EQ(fixed[0].index, coordinate);
      EXPECT_EQ(fixed[0].value, value);
    }
    Pose rounding = m.home;
    rounding[coordinate] = 1e-15;
    EXPECT_TRUE(ofKind(inverseKinematics(m, rounding), Kind::FixedCoordinate).empty()) << coordinate;
  }
}

// The value an unreachable rotary leg reports is the end of the range of
// distances from its platform joint to the crank-tip circle that the rod
// length misses: the nearest distance when the rod is too short, the farthest
// when it is too long. Checked against the circle sampled finely.
TEST(Ik, Issue14Case12_AnUnreachableLegReportsTheDistanceItsRodMisses) {
  int too_short = 0, too_long = 0;
  for (const Model& m : {test::rss6(), test::lift()}) {
    for (const double dz : {0.6, 0.3, -0.8 * m.home[kZ], -0.95 * m.home[kZ]}) {
      Pose pose = m.home;
      pose[kZ] += dz;
      const IkResult r = inverseKinematics(m, pose);
      for (const auto& v : ofKind(r, Kind::Unreachable)) {
        const Leg& leg = m.legs[v.index];
        const Vec3 P = pose.head<3>() + rotationOf(pose) * leg.platform;
        double nearest = 1e300, farthest = 0.0;
        constexpr int kSamples = 200000;
        for (int k = 0; k < kSamples; ++k) {
          const double d = (P - crankTip(leg, 2.0 * std::numbers::pi * k / kSamples)).norm();
          nearest = std::min(nearest, d);
          farthest = std::max(farthest, d);
        }
        SCOPED_TRACE(m.name + " dz " + std::to_string(dz) + " leg " + std::to_string(v.index + 1));
        EXPECT_DOUBLE_EQ(v.limit, leg.rod_length);
        if (nearest > leg.rod_length) {
          ++too_short;
          EXPECT_NEAR(v.value, nearest, 1e-9);
          EXPECT_NE(v.describe().find("from the nearest crank-tip position, more than"), std::string::npos)
              << v.describe();
        } else {
          ASSERT_LT(farthest, leg.rod_length);
          ++too_long;
          EXPECT_NEAR(v.value, farthest, 1e-9);
          EXPECT_NE(v.describe().find("from the farthest crank-tip position, less than"), std::string::npos)
              << v.describe();
        }
      }
    }
  }
  // Both ways of failing occurred.
  EXPECT_GT(too_short, 0);
  EXPECT_GT(too_long, 0);
}

TEST(Ik, ViolationKindNames) {
  EXPECT_STREQ(violationKindName(Kind::Stroke), "stroke");
  EXPECT_STREQ(violationKindName(Kind::LowerCone), "lower_cone");
  std::set<std::string> names;
  for (Kind k : {Kind::Unreachable, Kind::Stroke, Kind::ActuatorAngle, Kind::LowerCone, Kind::UpperCone,
                 Kind::FixedCoordinate, Kind::SerialAxisRange})
    names.insert(violationKindName(k));
  EXPECT_EQ(names.size(), 7u);
}

TEST(Ik, DescribeNamesLegValueAndLimit) {
  const Model m = test::regularHexapod();
  const IkResult r = inverseKinematics(m, makePose(0, 0, 2.7, 0, 0, 0));
  ASSERT_EQ(ofKind(r, Kind::Stroke).size(), 6u);
  for (const auto& v : ofKind(r, Kind::Stroke)) {
    const std::string s = v.describe();
    EXPECT_NE(s.find("leg " + std::to_string(v.index + 1)), std::string::npos) << s;
    EXPECT_NE(s.find("stroke"), std::string::npos) << s;
    EXPECT_NE(s.find("2.6"), std::string::npos) << s;  // the limit
    EXPECT_NE(s.find(" m"), std::string::npos) << s;   // the unit
  }
}

TEST(Ik, LegLengthsBatchEqualsSinglePose) {
  for (const Model& m : {test::regularHexapod(), test::irregularHexapod()}) {
    const HexapodGeometry g = hexapodGeometry(m);
    for (int i = 0; i < 6; ++i) {
      EXPECT_EQ(g.base.col(i), m.legs[i].base);
      EXPECT_EQ(g.platform.col(i), m.legs[i].platform);
    }
    std::mt19937_64 rng(99);
    std::vector<Pose> poses;
    for (int k = 0; k < 1000; ++k) poses.push_back(test::randomPoseNearHome(m, rng, 2.0));
    std::vector<Vec6> out(poses.size(), Vec6::Constant(-1.0));
    legLengthsBatch(g, poses, out);
    for (std::size_t k = 0; k < poses.size(); ++k) {
      const Vec6 single = legLengths(g, poses[k]);
      const std::vector<double> ref = test::prismaticLengths(m, poses[k]);
      for (int i = 0; i < 6; ++i) {
        ASSERT_NEAR(out[k][i], single[i], 1e-12) << "pose " << k << " leg " << i;
        ASSERT_NEAR(single[i], ref[i], 1e-12) << "pose " << k << " leg " << i;
      }
    }
    // Odd sizes exercise any block remainder.
    for (std::size_t n : {1u, 3u, 7u, 17u}) {
      std::vector<Vec6> part(n);
      legLengthsBatch(g, std::span<const Pose>(poses.data() + 5, n), part);
      for (std::size_t k = 0; k < n; ++k) EXPECT_LT((part[k] - legLengths(g, poses[5 + k])).norm(), 1e-12);
    }
  }
}

TEST(Ik, SerialAxisRange) {
  Model m = test::regularHexapod();
  SerialAxis turntable;
  turntable.name = "axis 7";
  turntable.endless = true;
  turntable.max_velocity = 4.0;
  turntable.max_acceleration = 1.75;
  SerialAxis roll;
  roll.name = "axis 8";
  roll.endless = false;
  roll.min = -1.0;
  roll.max = 1.2;
  roll.frame_on_parent.translation() = Vec3(0, 0, 0.5);
  roll.frame_on_parent.linear() = Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitY()).toRotationMatrix();
  m.serial_axes = {turntable, roll};
  checkModelConsistency(m);

  const std::vector<double> inside{10.0, 0.5};  // axis 7 is endless
  const IkResult ok = inverseKinematics(m, m.home, inside);
  EXPECT_TRUE(ok.withinLimits());
  ASSERT_EQ(ok.axis_angles.size(), 2u);
  EXPECT_DOUBLE_EQ(ok.axis_angles[0], 10.0);
  EXPECT_DOUBLE_EQ(ok.axis_angles[1], 0.5);

  const std::vector<double> above{0.0, 1.5};
  const IkResult r = inverseKinematics(m, m.home, above);
  const auto sv = ofKind(r, Kind::SerialAxisRange);
  ASSERT_EQ(sv.size(), 1u);
  EXPECT_EQ(sv[0].index, 1);
  EXPECT_DOUBLE_EQ(sv[0].value, 1.5);
  EXPECT_DOUBLE_EQ(sv[0].limit, 1.2);
  EXPECT_FALSE(r.withinLimits());
  EXPECT_TRUE(r.reachable);

  const std::vector<double> below{0.0, -1.01};
  const auto sb = ofKind(inverseKinematics(m, m.home, below), Kind::SerialAxisRange);
  ASSERT_EQ(sb.size(), 1u);
  EXPECT_DOUBLE_EQ(sb[0].limit, -1.0);
}

}  // namespace
}  // namespace stewart
