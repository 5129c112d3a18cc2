#include "engine/trajectory/marker_pose.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "engine/trajectory/marker_csv.hpp"
#include "tests/test_data.hpp"
#include "tests/test_support.hpp"

namespace stewart {
namespace {

using test::dominantPeriod;

using ::testing::HasSubstr;

constexpr int kFrames = 300;
constexpr double kRate = 100.0;

// The known motion of the rigid body the markers sit on: a breathing-like
// translation about a recorder-style position (~1 m from the recorder's
// origin, as in mm files) and a rotation about every axis.
Pose bodyPose(int frame) {
  const double w = 2.0 * std::numbers::pi * frame / 120.0;
  return makePose(0.10 + 0.004 * std::sin(w), 0.80 + 0.012 * std::sin(w + 0.3), 0.90 + 0.02 * std::cos(w),
                  0.08 * std::sin(w), -0.05 * std::cos(0.5 * w), 0.3 + 0.1 * std::sin(w + 1.0));
}

// Marker points in the body frame: their centroid (m3 taken as the mean of the
// last two) is the body origin, and they lie in the body's x-y plane.
std::vector<Vec3> bodyMarkers(bool four) {
  if (four) return {Vec3(-0.03, -0.02, 0.0), Vec3(0.03, -0.02, 0.0), Vec3(-0.01, 0.04, 0.0), Vec3(0.01, 0.04, 0.0)};
  return {Vec3(-0.03, -0.02, 0.0), Vec3(0.03, -0.02, 0.0), Vec3(0.0, 0.04, 0.0)};
}

// An extra marker "OTHER" first, so recording indices differ from the order of the chosen names.
MarkerRecording rigidBodyRecording(bool four) {
  const std::vector<Vec3> body = bodyMarkers(four);
  MarkerRecording r;
  r.source = "synthetic.csv";
  r.rate_hz = kRate;
  r.marker_names = {"OTHER", "A", "B", "C"};
  if (four) r.marker_names.push_back("D");
  for (int f = 0; f < kFrames; ++f) {
    const Eigen::Isometry3d T = transformOf(bodyPose(f));
    r.positions.push_back(Vec3(0.5, 0.5, 0.5));
    r.valid.push_back(1);
    for (const Vec3& c : body) {
      r.positions.push_back(T * c);
      r.valid.push_back(1);
    }
  }
  return r;
}

MarkerPoseOptions uncentred(bool four) {
  MarkerPoseOptions o;
  o.markers = four ? std::vector<std::string>{"A", "B", "C", "D"} : std::vector<std::string>{"A", "B", "C"};
  o.centre_on = false;
  return o;
}

void expectRelativeMotion(const PoseTrajectory& trajectory, double tolerance) {
  ASSERT_EQ(trajectory.sampleCount(), kFrames);
  const Mat3 R0 = rotationOf(trajectory.poses[0]);
  const Mat3 Q0 = rotationOf(bodyPose(0));
  for (int f = 0; f < kFrames; ++f) {
    const Vec3 displacement = trajectory.poses[f].head<3>() - trajectory.poses[0].head<3>();
    const Vec3 expected = bodyPose(f).head<3>() - bodyPose(0).head<3>();
    EXPECT_LT((displacement - expected).norm(), tolerance) << "frame " << f;
    const Mat3 relative = rotationOf(trajectory.poses[f]) * R0.transpose();
    const Mat3 expected_relative = rotationOf(bodyPose(f)) * Q0.transpose();
    EXPECT_LT((relative - expected_relative).norm(), tolerance) << "frame " << f;
  }
}

TEST(MarkerPose, ThreeMarkersRecoverTheRigidBodyMotion) {
  const PoseTrajectory t = markerPoseTrajectory(rigidBodyRecording(false), uncentred(false));
  expectRelativeMotion(t, 1e-9);
  EXPECT_EQ(t.origin, "synthetic.csv markers A,B,C");
  for (int f = 0; f < kFrames; ++f) {
    EXPECT_NEAR(t.times[f], f / kRate, 1e-15);
    // Uncentred, the position is the POI itself and the frame is the body's turned by pi about z:
    // y points from the POI to the midpoint of A and B, which is -y of the body.
    EXPECT_LT((t.poses[f].head<3>() - bodyPose(f).head<3>()).norm(), 1e-12);
    const Mat3 expected = rotationOf(bodyPose(f)) * Vec3(-1.0, -1.0, 1.0).asDiagonal();
    EXPECT_LT((rotationOf(t.poses[f]) - expected).norm(), 1e-9) << "frame " << f;
  }
}

TEST(MarkerPose, FourMarkersAverageTheLastTwo) {
  const PoseTrajectory t = markerPoseTrajectory(rigidBodyRecording(true), uncentred(true));
  expectRelativeMotion(t, 1e-9);
  EXPECT_EQ(t.origin, "synthetic.csv markers A,B,C+D");
  for (int f = 0; f < kFrames; f += 37)
    EXPECT_LT((t.poses[f].head<3>() - bodyPose(f).head<3>()).norm(), 1e-12) << "frame " << f;
}

// The frame is built as the paper says: z normal to the marker plane, y from the
// POI towards the midpoint of m1 and m2, x = y x z; right-handed and orthonormal.
TEST(MarkerPose, FramesAreOrthonormalRightHandedAndFollowThePaper) {
  const MarkerRecording r = rigidBodyRecording(true);
  const PoseTrajectory t = markerPoseTrajectory(r, uncentred(true));
  for (int f = 0; f < kFrames; ++f) {
    const Vec3 m1 = r.at(f, 1), m2 = r.at(f, 2), m3 = 0.5 * (r.at(f, 3) + r.at(f, 4));
    const Vec3 poi = (m1 + m2 + m3) / 3.0;
    const Mat3 R = rotationOf(t.poses[f]);
    EXPECT_LT((R.transpose() * R - Mat3::Identity()).norm(), 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    const Vec3 z = (m2 - m1).cross(m3 - m1).normalized();
    const Vec3 y = (0.5 * (m1 + m2) - poi).normalized();
    EXPECT_LT((R.col(2) - z).norm(), 1e-9) << "frame " << f;
    EXPECT_LT((R.col(1) - y).norm(), 1e-9) << "frame " << f;
    EXPECT_LT((R.col(0) - y.cross(z)).norm(), 1e-9) << "frame " << f;
  }
}

TEST(MarkerPose, NormalSignFollowsRecordingZAndIsKeptOverTime) {
  // Swapping m1 and m2 reverses the cross product; the sign rule makes z point along +z anyway.
  MarkerPoseOptions o = uncentred(false);
  o.markers = {"B", "A", "C"};
  const PoseTrajectory t = markerPoseTrajectory(rigidBodyRecording(false), o);
  const Vec3 z0 = rotationOf(t.poses[0]).col(2);
  EXPECT_GT(z0.z(), 0.0);
  for (int f = 0; f < kFrames; ++f) EXPECT_GT(rotationOf(t.poses[f]).col(2).dot(z0), 0.9) << "frame " << f;
  expectRelativeMotion(t, 1e-9);
}

TEST(MarkerPose, CentringPutsTheMeanPoseOnTheCentre) {
  MarkerPoseOptions o = uncentred(true);
  o.centre_on = true;
  o.centre = makePose(0.01, -0.02, 0.125, 0.05, -0.03, 0.2);
  const PoseTrajectory t = markerPoseTrajectory(rigidBodyRecording(true), o);
  Vec3 mean = Vec3::Zero();
  std::vector<Mat3> rotations;
  for (const Pose& p : t.poses) {
    mean += p.head<3>();
    rotations.push_back(rotationOf(p));
  }
  mean /= t.sampleCount();
  EXPECT_LT((mean - o.centre.head<3>()).norm(), 1e-12);
  EXPECT_LT((meanRotation(rotations) - rotationOf(o.centre)).norm(), 1e-9);
  expectRelativeMotion(t, 1e-9);
}

TEST(MarkerPose, ScaleRotationAndOffsetActAsDocumented) {
  const MarkerRecording r = rigidBodyRecording(false);
  const PoseTrajectory plain = markerPoseTrajectory(r, uncentred(false));
  MarkerPoseOptions o = uncentred(false);
  o.scale = 2.0;
  o.rotation_rpy = Vec3(0.1, -0.2, 0.3);
  o.offset = Vec3(1.0, -2.0, 3.0);
  const PoseTrajectory moved = markerPoseTrajectory(r, o);
  const Mat3 Rb = rotationFromRpy(0.1, -0.2, 0.3);
  for (int f = 0; f < kFrames; ++f) {
    const Vec3 expected = 2.0 * (Rb * plain.poses[f].head<3>()) + o.offset;
    EXPECT_LT((moved.poses[f].head<3>() - expected).norm(), 1e-12) << "frame " << f;
    EXPECT_LT((rotationOf(moved.poses[f]) - Rb * rotationOf(plain.poses[f])).norm(), 1e-9) << "frame " << f;
  }
}

TEST(MarkerPose, ShortGapsAreFilledAndReportedWithRecordingIndices) {
  MarkerRecording r = rigidBodyRecording(false);
  for (int f = 50; f <= 52; ++f) r.valid[static_cast<size_t>(f) * r.markerCount() + 2] = 0;  // marker "B"
  GapReport gaps;
  const PoseTrajectory t = markerPoseTrajectory(r, uncentred(false), &gaps);
  ASSERT_EQ(gaps.gaps.size(), 1u);
  EXPECT_EQ(gaps.gaps[0].marker, 2);
  EXPECT_EQ(gaps.gaps[0].first_frame, 50);
  EXPECT_EQ(gaps.gaps[0].last_frame, 52);
  EXPECT_TRUE(gaps.gaps[0].filled);
  // The positions were still there, but only the interpolation may be used: close to, not equal to, the truth.
  EXPECT_LT((t.poses[51].head<3>() - bodyPose(51).head<3>()).norm(), 1e-5);
}

TEST(MarkerPose, ErrorsNameWhatIsWrong) {
  const MarkerRecording r = rigidBodyRecording(false);
  MarkerPoseOptions o = uncentred(false);
  o.markers = {"A", "B", "X"};
  try {
    markerPoseTrajectory(r, o);
    FAIL() << "an unknown marker name must throw";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("\"X\""));
    EXPECT_THAT(e.what(), HasSubstr("OTHER, A, B, C"));
  }
  o.markers = {"A", "B"};
  EXPECT_THROW(markerPoseTrajectory(r, o), InputError);
  o.markers = {"A", "B", "A"};
  EXPECT_THROW(markerPoseTrajectory(r, o), InputError);

  MarkerRecording gappy = r;
  for (int f = 20; f <= 40; ++f) gappy.valid[static_cast<size_t>(f) * gappy.markerCount() + 3] = 0;  // "C"
  try {
    markerPoseTrajectory(gappy, uncentred(false));
    FAIL() << "a gap longer than max_gap_frames must throw";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("\"C\""));
    EXPECT_THAT(e.what(), HasSubstr("frames 20..40"));
  }
  MarkerPoseOptions allow = uncentred(false);
  allow.max_gap_frames = 21;
  EXPECT_NO_THROW(markerPoseTrajectory(gappy, allow));

  MarkerRecording no_rate = r;
  no_rate.rate_hz = 0.0;
  try {
    markerPoseTrajectory(no_rate, uncentred(false));
    FAIL() << "rate 0 must throw";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("rate unknown, give rate_hz"));
  }

  MarkerRecording collinear = r;
  for (int f = 0; f < kFrames; ++f) {
    const size_t row = static_cast<size_t>(f) * collinear.markerCount();
    collinear.positions[row + 3] = 0.5 * (collinear.positions[row + 1] + collinear.positions[row + 2]);
  }
  try {
    markerPoseTrajectory(collinear, uncentred(false));
    FAIL() << "collinear markers must throw";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("collinear at frame 0"));
  }
}

TEST(MarkerPose, MeanRotationOfSymmetricSpreadIsTheMiddle) {
  const Mat3 middle = rotationFromRpy(0.2, -0.1, 0.4);
  std::vector<Mat3> rotations;
  for (double a : {-0.3, 0.3}) {
    rotations.push_back(middle * rotationFromRpy(a, 0.0, 0.0));
    rotations.push_back(middle * rotationFromRpy(0.0, 0.0, a));
  }
  EXPECT_LT((meanRotation(rotations) - middle).norm(), 1e-12);
  EXPECT_LT((meanRotation({}) - Mat3::Identity()).norm(), 1e-15);
}

// ---- The real chest recording (../shared/data/chest, see PROVENANCE.md there).

// The positions projected on their principal direction (largest variance).
std::vector<double> dominantTranslation(const PoseTrajectory& t, Vec3* direction) {
  Vec3 mean = Vec3::Zero();
  for (const Pose& p : t.poses) mean += p.head<3>();
  mean /= t.sampleCount();
  Mat3 covariance = Mat3::Zero();
  for (const Pose& p : t.poses) covariance += (p.head<3>() - mean) * (p.head<3>() - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3> eigen(covariance);
  *direction = eigen.eigenvectors().col(2);
  std::vector<double> projection;
  for (const Pose& p : t.poses) projection.push_back(direction->dot(p.head<3>() - mean));
  return projection;
}

double peakToPeak(const std::vector<double>& v, int first, int last) {
  const auto [low, high] = std::minmax_element(v.begin() + first, v.begin() + last);
  return *high - *low;
}

// The recording holds ~1000 frames of quiet breathing (about 7 mm, a period of
// ~357 frames) and then deep breaths (about 40 mm, ~700 frames).
// Rate: the source does not state it. Quiet breathing at rest takes 3..5 s
// (12..20 breaths a minute), which puts the rate at 70..120 Hz; 100 Hz, a
// common optical motion-capture rate, is assumed: 3.6 s per quiet breath, 7 s
// per deep one. Only the times depend on it; every check here is in frames.
// Markers: the 30 markers form 10 columns of 3 around the torso; the front is
// where the chest wall moves most (columns M01-M03 and M28-M30, the two nearest
// the middle of the front). As in the paper (R11, L12, R21, L22), m1 and m2 are
// a left-right pair in the middle row (M02, M29, 55 mm apart) and the averaged
// m3 is the pair below them (M03, M30, about 90 mm lower): a triangle around
// the lower sternum.
TEST(MarkerPose, ChestRecordingGivesASmoothBreathingMotion) {
  STEWART_REQUIRE_SHARED_DATA();
  MarkerCsvOptions csv;
  csv.rate_hz = 100.0;
  csv.length_unit = "mm";
  const MarkerRecording r = readMarkerCsv(test::sharedDataDir() / "chest" / "ChestVolume_sample_data.csv", csv);
  MarkerPoseOptions o;
  o.markers = {"M02", "M29", "M03", "M30"};
  o.centre = makePose(0.0, 0.0, 0.125, 0.0, 0.0, 0.0);
  const PoseTrajectory t = markerPoseTrajectory(r, o);
  ASSERT_EQ(t.sampleCount(), 2309);
  EXPECT_NEAR(t.duration(), 23.08, 1e-12);

  Vec3 direction;
  const std::vector<double> breathing = dominantTranslation(t, &direction);
  const double quiet = peakToPeak(breathing, 0, 1000);
  const double deep = peakToPeak(breathing, 1000, t.sampleCount());
  EXPECT_GT(quiet, 0.003);
  EXPECT_LT(quiet, 0.015);
  // Deep breaths move the lower chest wall by several centimetres.
  EXPECT_GT(deep, 0.02);
  EXPECT_LT(deep, 0.05);

  double max_step = 0.0, max_tilt = 0.0;
  const Mat3 R_centre = rotationOf(o.centre);
  for (int f = 0; f < t.sampleCount(); ++f) {
    if (f > 0) max_step = std::max(max_step, (t.poses[f].head<3>() - t.poses[f - 1].head<3>()).norm());
    const Eigen::AngleAxisd deviation(rotationOf(t.poses[f]) * R_centre.transpose());
    max_tilt = std::max(max_tilt, std::abs(deviation.angle()));
  }
  // No jumps: a frame moves a small fraction of even a quiet breath.
  EXPECT_LT(max_step, 0.1 * quiet);
  // The marker plane tilts by a few degrees from its mean as the chest rises.
  EXPECT_LT(max_tilt, 8.0 * std::numbers::pi / 180.0);

  const int period = dominantPeriod(breathing, 1200);
  EXPECT_GE(period, 600);
  EXPECT_LE(period, 800);
  const int quiet_period = dominantPeriod(std::vector<double>(breathing.begin(), breathing.begin() + 1000), 800);
  EXPECT_GE(quiet_period, 300);
  EXPECT_LE(quiet_period, 420);
}

// The README's figures for this recording (section Trajectories), to the
// precision they are printed with: the largest frame-to-frame step 0.31 mm,
// a tilt below 5 degrees, a dominant period of 709 frames; quiet breathing of
// 7.4 mm and about 357 frames over the first 1000 frames, then deep breaths
// of 40 mm and about 698 frames.
TEST(MarkerPose, Issue14Case12_ChestRecordingMatchesTheReadmeFiguresToTheirPrintedPrecision) {
  STEWART_REQUIRE_SHARED_DATA();
  MarkerCsvOptions csv;
  csv.rate_hz = 100.0;
  csv.length_unit = "mm";
  const MarkerRecording r = readMarkerCsv(test::sharedDataDir() / "chest" / "ChestVolume_sample_data.csv", csv);
  MarkerPoseOptions o;
  o.markers = {"M02", "M29", "M03", "M30"};
  o.centre = makePose(0.0, 0.0, 0.125, 0.0, 0.0, 0.0);
  const PoseTrajectory t = markerPoseTrajectory(r, o);
  ASSERT_EQ(t.sampleCount(), 2309);
  double max_step = 0.0, max_tilt = 0.0;
  const Mat3 R_centre = rotationOf(o.centre);
  for (int f = 0; f < t.sampleCount(); ++f) {
    if (f > 0) max_step = std::max(max_step, (t.poses[f].head<3>() - t.poses[f - 1].head<3>()).norm());
    max_tilt = std::max(max_tilt, std::abs(Eigen::AngleAxisd(rotationOf(t.poses[f]) * R_centre.transpose()).angle()));
  }
  EXPECT_NEAR(max_step, 0.31e-3, 0.005e-3);
  EXPECT_LT(max_tilt, 5.0 * std::numbers::pi / 180.0);
  Vec3 direction;
  const std::vector<double> breathing = dominantTranslation(t, &direction);
  const std::vector<double> quiet(breathing.begin(), breathing.begin() + 1000);
  const std::vector<double> deep(breathing.begin() + 1000, breathing.end());
  EXPECT_EQ(dominantPeriod(breathing, 1200), 709);
  EXPECT_NEAR(peakToPeak(breathing, 0, 1000), 7.4e-3, 0.05e-3);
  EXPECT_EQ(dominantPeriod(quiet, 800), 357);
  EXPECT_NEAR(peakToPeak(breathing, 1000, t.sampleCount()), 40e-3, 0.5e-3);
  EXPECT_EQ(dominantPeriod(deep, 1200), 698);
}

}  // namespace
}  // namespace stewart
