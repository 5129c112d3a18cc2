#include "engine/trajectory/marker_csv.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <numeric>
#include <string>
#include <vector>

#include "tests/test_data.hpp"

namespace stewart {
namespace {

using ::testing::HasSubstr;

// A file in the build's test-output folder named after the running test (so
// nothing is left in /tmp and parallel tests never share a file).
std::filesystem::path writeTemp(const std::string& suffix, const std::string& content) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto dir = std::filesystem::path(STEWART_TEST_OUTPUT_DIR) / "marker_csv";
  std::filesystem::create_directories(dir);
  const auto path = dir / (std::string(info->test_suite_name()) + "_" + info->name() + suffix);
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

// The InputError message of reading `path`, or "" if it did not throw.
std::string readError(const std::filesystem::path& path, const MarkerCsvOptions& options) {
  try {
    readMarkerCsv(path, options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

MarkerCsvOptions at100Hz(const std::string& unit = "mm") {
  MarkerCsvOptions options;
  options.rate_hz = 100.0;
  options.length_unit = unit;
  return options;
}

std::filesystem::path chestFile() {
  return test::sharedDataDir() / "chest" / "ChestVolume_sample_data.csv";
}

TEST(MarkerCsvChest, ReadsThirtyMarkersInMetres) {
  STEWART_REQUIRE_SHARED_DATA();
  MarkerCsvDetails details;
  const MarkerRecording r = readMarkerCsv(chestFile(), at100Hz(), &details);
  EXPECT_EQ(details.layout, MarkerCsvLayout::kPlain);
  ASSERT_EQ(r.markerCount(), 30);
  EXPECT_EQ(r.frameCount(), 2309);
  EXPECT_EQ(r.rate_hz, 100.0);
  EXPECT_EQ(r.first_frame, 0);
  EXPECT_EQ(r.source, chestFile().string());
  std::vector<std::string> names = r.marker_names;
  std::sort(names.begin(), names.end());
  for (int m = 0; m < 30; ++m) {
    const std::string expected = (m + 1 < 10 ? "M0" : "M") + std::to_string(m + 1);
    EXPECT_EQ(names[m], expected);
  }
  // The file's columns start "M19 X,M19 Y,M19 Z,M10 X"; line 2 starts -108.966,664.901,974.120,-158.588;
  // line 3 starts -108.909. Millimetres become metres.
  EXPECT_EQ(r.marker_names[0], "M19");
  EXPECT_EQ(r.marker_names[1], "M10");
  EXPECT_NEAR(r.at(0, 0).x(), -0.108966, 1e-12);
  EXPECT_NEAR(r.at(0, 0).y(), 0.664901, 1e-12);
  EXPECT_NEAR(r.at(0, 0).z(), 0.974120, 1e-12);
  EXPECT_NEAR(r.at(0, 1).x(), -0.158588, 1e-12);
  EXPECT_NEAR(r.at(1, 0).x(), -0.108909, 1e-12);
  EXPECT_EQ(details.missing_samples, 0);
  EXPECT_EQ(std::count(r.valid.begin(), r.valid.end(), 0), 0);
  EXPECT_TRUE(details.ignored_columns.empty());
}

// The dominant period of x: the first autocorrelation peak after it first turns negative.
int dominantPeriod(const std::vector<double>& x, int max_lag) {
  const int n = static_cast<int>(x.size());
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / n;
  const auto correlation = [&](int lag) {  // Pearson correlation of x[t] and x[t + lag]
    double sxy = 0, sxx = 0, syy = 0;
    for (int t = 0; t + lag < n; ++t) {
      const double a = x[t] - mean, b = x[t + lag] - mean;
      sxy += a * b;
      sxx += a * a;
      syy += b * b;
    }
    return sxy / std::sqrt(sxx * syy);
  };
  std::vector<double> r(static_cast<std::size_t>(max_lag) + 1);
  for (int lag = 0; lag <= max_lag; ++lag) r[lag] = correlation(lag);
  int lag = 1;
  while (lag < max_lag && r[lag] > 0.0) ++lag;
  int best = lag;
  for (; lag <= max_lag; ++lag)
    if (r[lag] > r[best]) best = lag;
  return best;
}

TEST(MarkerCsvChest, DominantBreathingPeriodIsAbout770Frames) {
  STEWART_REQUIRE_SHARED_DATA();
  const MarkerRecording r = readMarkerCsv(chestFile(), at100Hz());
  const int frames = r.frameCount();
  // Mean of the markers per frame; the coordinate that varies most carries the breathing.
  std::array<std::vector<double>, 3> mean;
  for (auto& m : mean) m.assign(frames, 0.0);
  for (int f = 0; f < frames; ++f)
    for (int m = 0; m < r.markerCount(); ++m)
      for (int k = 0; k < 3; ++k) mean[k][f] += r.at(f, m)[k] / r.markerCount();
  const auto variance = [&](const std::vector<double>& v) {
    const double mu = std::accumulate(v.begin(), v.end(), 0.0) / v.size();
    double s = 0;
    for (double x : v) s += (x - mu) * (x - mu);
    return s / v.size();
  };
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (variance(mean[k]) > variance(mean[axis])) axis = k;
  EXPECT_EQ(axis, 2) << "the chest rises and falls along the capture's z";
  // PROVENANCE's "about 770 frames" is the strongest DFT bin: 2309 / 3 = 769.7 frames (the neighbouring bins
  // are 1154 and 577 frames, so that figure is coarse).
  const std::vector<double>& z = mean[axis];
  const double z_mean = std::accumulate(z.begin(), z.end(), 0.0) / frames;
  int best_bin = 1;
  double best_power = 0.0;
  for (int k = 1; k < 50; ++k) {
    double c = 0.0, s = 0.0;
    for (int t = 0; t < frames; ++t) {
      const double phase = 2.0 * std::numbers::pi * k * t / frames;
      c += (z[t] - z_mean) * std::cos(phase);
      s += (z[t] - z_mean) * std::sin(phase);
    }
    if (c * c + s * s > best_power) {
      best_power = c * c + s * s;
      best_bin = k;
    }
  }
  EXPECT_EQ(best_bin, 3);
  EXPECT_NEAR(static_cast<double>(frames) / best_bin, 770.0, 77.0);
  // The autocorrelation resolves the period finely: 698 frames. The breathing is irregular (shallow for the
  // first ~1000 frames, then two deep breaths), so this is near the lower edge of 770 +- 10%.
  const int period = dominantPeriod(z, frames * 2 / 3);
  RecordProperty("breathing_period_frames", period);
  EXPECT_NEAR(period, 770, 77);
  EXPECT_NEAR(period, 698, 5);
}

TEST(MarkerCsvPlain, ToleratesBomCrlfQuotesTrailingCommasAndIgnoresFrameAndTimeColumns) {
  const std::string text =
      "\xEF\xBB\xBF"
      "Frame, \"Time (s)\", \" A X \",\"A Y\",A Z,B_x,B_y,B_z,\r\n"
      "\r\n"
      "1,0.00,1.5,2,3,10,20,30,\r\n"
      "2,0.01,,2,3,nan,NaN,NAN,\r\n"
      "3,0.02, +1.5e1 , -2 ,\"3\",1,2,3\r\n"
      ",,,,,,,,\r\n"
      "\r\n";
  const auto path = writeTemp(".csv", text);
  MarkerCsvDetails details;
  const MarkerRecording r = readMarkerCsv(path, at100Hz("cm"), &details);
  ASSERT_EQ(r.marker_names, (std::vector<std::string>{"A", "B"}));
  EXPECT_EQ(details.ignored_columns, (std::vector<std::string>{"Frame", "Time (s)"}));
  ASSERT_EQ(r.frameCount(), 3);  // the trailing row of commas is dropped
  EXPECT_TRUE(r.isValid(0, 0));
  EXPECT_NEAR(r.at(0, 0).x(), 0.015, 1e-15);
  EXPECT_NEAR(r.at(0, 1).z(), 0.30, 1e-15);
  EXPECT_FALSE(r.isValid(1, 0));  // one blank cell makes the sample missing
  EXPECT_FALSE(r.isValid(1, 1));
  EXPECT_TRUE(std::isnan(r.at(1, 0).x()));
  EXPECT_NEAR(r.at(2, 0).x(), 0.15, 1e-15);
  EXPECT_NEAR(r.at(2, 0).y(), -0.02, 1e-15);
  EXPECT_NEAR(r.at(2, 0).z(), 0.03, 1e-15);
  EXPECT_EQ(details.missing_samples, 2);
  EXPECT_EQ(details.file_length_unit, "cm");
  EXPECT_EQ(r.rate_hz, 100.0);
}

TEST(MarkerCsvPlain, MetresAndRowsOfCommasInsideAreFramesWithoutSamples) {
  const auto path = writeTemp(".csv", "P X,P Y,P Z\n1,2,3\n,,\n4,5,6\n");
  const MarkerRecording r = readMarkerCsv(path, at100Hz("m"));
  ASSERT_EQ(r.frameCount(), 3);
  EXPECT_FALSE(r.isValid(1, 0));
  EXPECT_EQ(r.at(2, 0), Vec3(4, 5, 6));
}

TEST(MarkerCsvErrors, BadNumberNamesFileLineColumnAndText) {
  const auto path = writeTemp(".csv", "M01 X,M01 Y,M01 Z,M03 X,M03 Y,M03 Z\n1,2,3,4,5,6\n1,2,3,4,1.2.3,6\n");
  EXPECT_EQ(readError(path, at100Hz()), path.string() + ": line 3, column \"M03 Y\": expected a number, got \"1.2.3\"");
}

TEST(MarkerCsvErrors, InfinityAndWordsAreNotNumbers) {
  const auto path = writeTemp(".csv", "M01 X,M01 Y,M01 Z\n1,inf,3\n");
  EXPECT_THAT(readError(path, at100Hz()), HasSubstr(": line 2, column \"M01 Y\": expected a number, got \"inf\""));
  const auto words = writeTemp("_words.csv", "M01 X,M01 Y,M01 Z\n1,2,abc\n");
  EXPECT_THAT(readError(words, at100Hz()), HasSubstr(": line 2, column \"M01 Z\": expected a number, got \"abc\""));
}

TEST(MarkerCsvErrors, WrongCellCountNamesLineAndBothCounts) {
  const auto path = writeTemp(".csv", "M01 X,M01 Y,M01 Z,M02 X,M02 Y,M02 Z\n1,2,3,4,5,6\n\n1,2,3,4,5\n");
  EXPECT_EQ(readError(path, at100Hz()), path.string() + ": line 4: 5 cells, expected 6 as in the header (line 1)");
  const auto longer = writeTemp("_long.csv", "M01 X,M01 Y,M01 Z\n1,2,3,4\n");
  EXPECT_EQ(readError(longer, at100Hz()), longer.string() + ": line 2: 4 cells, expected 3 as in the header (line 1)");
}

TEST(MarkerCsvErrors, UnknownUnitNamesItAndTheAcceptedOnes) {
  const auto path = writeTemp(".csv", "M01 X,M01 Y,M01 Z\n1,2,3\n");
  const std::string message = readError(path, at100Hz("in"));
  EXPECT_THAT(message, HasSubstr(path.string() + ": "));
  EXPECT_THAT(message, HasSubstr("unknown length unit \"in\""));
  EXPECT_THAT(message, HasSubstr("\"mm\", \"cm\", \"m\""));
}

TEST(MarkerCsvErrors, MissingRateForPlainCsv) {
  const auto path = writeTemp(".csv", "M01 X,M01 Y,M01 Z\n1,2,3\n");
  const std::string message = readError(path, MarkerCsvOptions{});
  EXPECT_THAT(message, HasSubstr(path.string() + ": the sampling rate must be given"));
  EXPECT_THAT(message, HasSubstr("header on line 1"));
  MarkerCsvOptions negative;
  negative.rate_hz = -5;
  EXPECT_THAT(readError(path, negative), HasSubstr("must be a positive number"));
}

TEST(MarkerCsvErrors, HeaderWithoutTriplets) {
  const auto path = writeTemp(".csv", "\n1.0,2.0,3.0\n4,5,6\n");
  EXPECT_THAT(readError(path, at100Hz()),
              HasSubstr(path.string() + ": line 2: the header has no NAME X, NAME Y, NAME Z column triplets"));
}

TEST(MarkerCsvErrors, ColumnsThatAreNeitherTripletsNorFrameOrTime) {
  const auto extra = writeTemp(".csv", "M01 X,M01 Y,M01 Z,Force\n1,2,3,4\n");
  EXPECT_EQ(readError(extra, at100Hz()),
            extra.string() +
                ": line 1, column \"Force\": column 4 is neither part of a NAME X, NAME Y, NAME Z triplet nor a frame "
                "or time column");
  const auto broken = writeTemp("_broken.csv", "M01 X,M01 Z,M01 Y\n1,2,3\n");
  EXPECT_THAT(
      readError(broken, at100Hz()),
      HasSubstr(": line 1, column \"M01 X\": expected \"M01 Y\" in column 2 (columns come in X, Y, Z triplets), "
                "got \"M01 Z\""));
  const auto twice = writeTemp("_twice.csv", "M01 X,M01 Y,M01 Z,M01 X,M01 Y,M01 Z\n1,2,3,4,5,6\n");
  EXPECT_THAT(readError(twice, at100Hz()), HasSubstr(": line 1, column \"M01 X\": marker \"M01\" appears twice"));
}

TEST(MarkerCsvErrors, EmptyFileAndHeaderOnly) {
  const auto empty = writeTemp(".csv", "");
  EXPECT_EQ(readError(empty, at100Hz()),
            empty.string() + ": line 1: empty file, expected a header row of NAME X, NAME Y, NAME Z columns");
  const auto blank = writeTemp("_blank.csv", "\xEF\xBB\xBF\r\n\r\n");
  EXPECT_THAT(readError(blank, at100Hz()), HasSubstr(blank.string() + ": line 2: empty file"));
  const auto header_only = writeTemp("_header.csv", "M01 X,M01 Y,M01 Z\r\n");
  EXPECT_EQ(readError(header_only, at100Hz()),
            header_only.string() + ": line 1: the header is not followed by any data rows");
}

TEST(MarkerCsvErrors, MissingFile) {
  const auto path = std::filesystem::temp_directory_path() / "stewart_no_such_marker_file.csv";
  EXPECT_EQ(readError(path, at100Hz()), path.string() + ": cannot open the marker CSV file: No such file or directory");
}

TEST(MarkerCsvErrors, Issue14Case07_ADirectoryAsTheFileIsAnInputErrorNamingIt) {
  // Before: the size of a directory (seek to its end) was taken for the file's and
  // allocated, so reading threw std::bad_alloc (an internal error, exit 1).
  const auto dir = std::filesystem::path(STEWART_TEST_OUTPUT_DIR) / "marker_csv" / "a_directory.csv";
  std::filesystem::create_directories(dir);
  EXPECT_EQ(readError(dir, at100Hz()),
            dir.string() + ": is a directory, expected a regular file (the marker CSV file)");
}

// A Vicon Nexus export: a Devices section first, then Trajectories with blank cells where markers dropped out.
const char* const kViconExport =
    "Devices\r\n"
    "1000\r\n"
    ",,Force Plate 1 - Force,,,\r\n"
    "Frame,Sub Frame,Fx,Fy,Fz\r\n"
    ",,N,N,N\r\n"
    "120,0,1.0,2.0,700.0\r\n"
    "120,1,1.1,2.1,701.0\r\n"
    "\r\n"
    "Trajectories\r\n"
    "100\r\n"
    ",,Patient:LASI,,,Patient:RASI,,,Patient:STRN,,,\r\n"
    "Frame,Sub Frame,X,Y,Z,X,Y,Z,X,Y,Z\r\n"
    ",,mm,mm,mm,mm,mm,mm,mm,mm,mm\r\n"
    "120,0,-120.5,250.25,950.0,130.5,251.0,948.5,2.5,150.0,1250.75\r\n"
    "121,0,-120.6,250.35,950.1,,,,2.6,150.1,1250.85\r\n"
    "122,0,-120.7,250.45,950.2,,,,2.7,150.2,1250.95\r\n"
    "123,0,-120.8,250.55,950.3,130.8,251.3,948.8,,,\r\n"
    "124,0,-120.9,250.65,950.4,130.9,251.4,948.9,2.9,150.4,1251.15\r\n"
    "\r\n";

TEST(MarkerCsvVicon, ReadsTrajectoriesSectionAfterDevices) {
  const auto path = writeTemp(".csv", kViconExport);
  MarkerCsvDetails details;
  const MarkerRecording r = readMarkerCsv(path, MarkerCsvOptions{}, &details);
  EXPECT_EQ(details.layout, MarkerCsvLayout::kVicon);
  EXPECT_EQ(r.marker_names, (std::vector<std::string>{"LASI", "RASI", "STRN"}));
  EXPECT_EQ(details.full_names, (std::vector<std::string>{"Patient:LASI", "Patient:RASI", "Patient:STRN"}));
  EXPECT_EQ(details.subjects, (std::vector<std::string>{"Patient", "Patient", "Patient"}));
  EXPECT_EQ(details.file_length_unit, "mm");
  EXPECT_EQ(r.rate_hz, 100.0);
  EXPECT_EQ(r.first_frame, 119);  // Vicon frame 120 is the 120th frame, zero-based 119
  ASSERT_EQ(r.frameCount(), 5);
  EXPECT_NEAR(r.at(0, 0).x(), -0.1205, 1e-15);
  EXPECT_NEAR(r.at(0, 2).z(), 1.25075, 1e-15);
  EXPECT_NEAR(r.at(4, 1).y(), 0.2514, 1e-15);
  EXPECT_FALSE(r.isValid(1, 1));
  EXPECT_FALSE(r.isValid(2, 1));
  EXPECT_FALSE(r.isValid(3, 2));
  EXPECT_TRUE(r.isValid(3, 1));
  EXPECT_EQ(details.missing_samples, 3);
  EXPECT_EQ(r.markerIndex("STRN"), 2);
}

TEST(MarkerCsvVicon, DetectedFromItsFirstLineAndRateMustAgree) {
  EXPECT_EQ(detectMarkerCsvLayout(kViconExport), MarkerCsvLayout::kVicon);
  EXPECT_EQ(detectMarkerCsvLayout("\xEF\xBB\xBF\nTrajectories,,,\n"), MarkerCsvLayout::kVicon);
  EXPECT_EQ(detectMarkerCsvLayout("Frame,A X,A Y,A Z\n"), MarkerCsvLayout::kPlain);
  const auto path = writeTemp(".csv", kViconExport);
  EXPECT_EQ(readMarkerCsv(path, at100Hz()).rate_hz, 100.0);
  MarkerCsvOptions other;
  other.rate_hz = 120;
  EXPECT_EQ(readError(path, other), path.string() +
                                        ": line 10: the file's rate is 100 Hz but the rate given is 120 "
                                        "(give 0 to use the file's rate)");
}

TEST(MarkerCsvVicon, SameMarkerNameOnTwoSubjectsKeepsFullNamesAndUnitsComeFromTheFile) {
  const auto path = writeTemp(".csv",
                              "Trajectories\n250\n,,A:TOP,,,B:TOP,,,\nFrame,Sub Frame,X,Y,Z,X,Y,Z\n,,m,m,m,cm,cm,cm\n"
                              "1,0,1,2,3,10,20,30\n2,0,1,2,3,10,20,30\n");
  MarkerCsvOptions options;
  options.length_unit = "cm";  // not used for Vicon files, which state their units
  const MarkerRecording r = readMarkerCsv(path, options);
  EXPECT_EQ(r.marker_names, (std::vector<std::string>{"A:TOP", "B:TOP"}));
  EXPECT_EQ(r.rate_hz, 250.0);
  EXPECT_EQ(r.first_frame, 0);
  EXPECT_EQ(r.at(1, 0), Vec3(1, 2, 3));
  EXPECT_NEAR(r.at(1, 1).z(), 0.30, 1e-15);
}

// A rate of 1e30 Hz put every sample at time zero; motion capture runs at up to a few kHz.
TEST(MarkerCsvVicon, Issue14Case09_ImplausibleRatesAreRefused) {
  const auto too_fast = writeTemp("_too_fast.csv", "Trajectories\n1e30\n,,S:A,,\n");
  EXPECT_EQ(readError(too_fast, {}), too_fast.string() +
                                         ": line 2: the Trajectories rate is 1e+30 Hz, expected a "
                                         "rate in (0, 100000] Hz");
  const auto plain = writeTemp(".csv", "M01 X,M01 Y,M01 Z\n1,2,3\n");
  MarkerCsvOptions options;
  options.rate_hz = 1e30;
  EXPECT_THAT(readError(plain, options), HasSubstr(plain.string() + ": rate 1e+30 Hz must be a positive number up to "
                                                                    "100000 Hz"));
}

TEST(MarkerCsvVicon, Errors) {
  const auto no_traj =
      writeTemp("_notraj.csv", "Devices\n1000\n,,FP,,\nFrame,Sub Frame,Fx,Fy,Fz\n,,N,N,N\n1,0,1,2,3\n");
  EXPECT_EQ(readError(no_traj, {}),
            no_traj.string() + ": Vicon CSV has no Trajectories section (sections found: Devices)");

  const auto unit =
      writeTemp("_unit.csv", "Trajectories\n100\n,,S:A,,\nFrame,Sub Frame,X,Y,Z\n,,in,in,in\n1,0,1,2,3\n");
  EXPECT_EQ(readError(unit, {}),
            unit.string() + ": line 5, column \"S:A X\": unknown unit \"in\", expected \"mm\", \"cm\" or \"m\"");

  const auto skip =
      writeTemp("_skip.csv", "Trajectories\n100\n,,S:A,,\nFrame,Sub Frame,X,Y,Z\n,,mm,mm,mm\n1,0,1,2,3\n3,0,1,2,3\n");
  EXPECT_EQ(readError(skip, {}),
            skip.string() + ": line 7, column \"Frame\": expected frame 2, got 3 (frames must be consecutive)");

  const auto bad = writeTemp("_bad.csv", "Trajectories\n100\n,,S:A,,\nFrame,Sub Frame,X,Y,Z\n,,mm,mm,mm\n1,0,1,x,3\n");
  EXPECT_EQ(readError(bad, {}), bad.string() + ": line 6, column \"S:A Y\": expected a number, got \"x\"");

  const auto count =
      writeTemp("_count.csv", "Trajectories\n100\n,,S:A,,\nFrame,Sub Frame,X,Y,Z\n,,mm,mm,mm\n1,0,1,2\n");
  EXPECT_EQ(readError(count, {}), count.string() + ": line 6: 4 cells, expected 5 as in the header (line 4)");

  const auto rate = writeTemp("_rate.csv", "Trajectories\nfast\n");
  EXPECT_EQ(readError(rate, {}), rate.string() + ": line 2: expected the Trajectories rate in Hz, got \"fast\"");

  const auto truncated = writeTemp("_truncated.csv", "Trajectories\n100\n,,S:A,,\n");
  EXPECT_THAT(readError(truncated, {}),
              HasSubstr(": line 4: expected the \"Frame,Sub Frame,X,Y,Z,...\" row of the Trajectories section (line "
                        "1), got the end of the file"));
}

}  // namespace
}  // namespace stewart
