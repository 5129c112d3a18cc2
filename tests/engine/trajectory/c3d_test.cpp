#include "engine/trajectory/c3d.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "engine/core/error.hpp"
#include "tests/test_data.hpp"

namespace stewart {
namespace {

std::vector<std::uint8_t> readBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::filesystem::path qualisysPath() {
  return test::sharedDataDir() / "c3d" / "ezc3d_Qualisys.c3d";
}
std::filesystem::path optotrakPath() {
  return test::sharedDataDir() / "c3d" / "ezc3d_Optotrak.c3d";
}

// The message of the InputError that parsing `bytes` throws, or "" if none.
std::string parseError(const std::vector<std::uint8_t>& bytes, const std::string& name) {
  try {
    parseC3d(bytes, name);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// ---------------------------------------------------------------------------
// A small C3D writer for synthetic files, following the public format: header
// block, one parameter block, then the data blocks.

struct SyntheticPoint {
  double x, y, z;     // in file units (already scaled for integer data)
  int residual_word;  // camera mask << 8 | residual byte; -1 for invalid
};

struct SyntheticSpec {
  C3dProcessor processor = C3dProcessor::Intel;
  bool float_data = false;
  double scale = 0.5;  // |POINT:SCALE|; the sign is set from float_data
  int first_frame_one_based = 5;
  double rate = 50.0;
  int analog_channels = 2;
  int analog_samples_per_frame = 2;
  int declared_point_used = -1;  // POINT:USED if different from the real count
  // When set, the header's frame range is 65535..65535 and TRIAL:ACTUAL_START_FIELD
  // / ACTUAL_END_FIELD hold the 32-bit one-based range.
  std::int64_t trial_first_one_based = -1;
  std::vector<std::string> labels{"HEAD", "TOE"};
  std::string units = "mm";
  // The header's scale and rate words (4-5, 11-12) when they should disagree
  // with POINT:SCALE and POINT:RATE (real files sometimes do; the parameters win).
  std::optional<double> header_scale;
  std::optional<double> header_rate;
  bool write_point_scale = true;  // false: no POINT:SCALE, the header's word is all there is
  // When set, header word 9 (data start block) is 0 and POINT:DATA_START holds
  // this value as a float: the reader must take the block from the parameter.
  std::optional<float> data_start_float;
  std::vector<std::vector<SyntheticPoint>> frames;  // frames[f][point]
};

class Writer {
 public:
  explicit Writer(C3dProcessor p) : processor_(p) {}
  std::vector<std::uint8_t> bytes;

  void u8(int v) { bytes.push_back(static_cast<std::uint8_t>(v)); }
  void i16(int v) {
    const auto u = static_cast<std::uint16_t>(v);
    if (processor_ == C3dProcessor::Mips) {
      u8(u >> 8);
      u8(u & 0xFF);
    } else {
      u8(u & 0xFF);
      u8(u >> 8);
    }
  }
  void f32(float f) {
    if (processor_ == C3dProcessor::Dec) {
      // VAX F-float: the IEEE bit pattern of 4 f (for normal numbers), high word first.
      const auto bits = std::bit_cast<std::uint32_t>(f * 4.0f);
      const std::uint32_t hi = f == 0.0f ? 0 : bits >> 16, lo = f == 0.0f ? 0 : bits & 0xFFFF;
      u8(hi & 0xFF);
      u8(hi >> 8);
      u8(lo & 0xFF);
      u8(lo >> 8);
      return;
    }
    const auto bits = std::bit_cast<std::uint32_t>(f);
    if (processor_ == C3dProcessor::Mips)
      for (int i = 3; i >= 0; --i) u8((bits >> (8 * i)) & 0xFF);
    else
      for (int i = 0; i < 4; ++i) u8((bits >> (8 * i)) & 0xFF);
  }
  void padTo(std::size_t n) { bytes.resize(n, 0); }
  void poke16(std::size_t at, int v) {
    Writer w(processor_);
    w.i16(v);
    bytes[at] = w.bytes[0];
    bytes[at + 1] = w.bytes[1];
  }

  // A parameter record; `payload` is type, dims, data, description (in file format).
  void parameter(int group_id, const std::string& name, const std::vector<std::uint8_t>& payload, bool last) {
    u8(static_cast<int>(name.size()));
    u8(group_id);
    for (char c : name) u8(c);
    i16(last ? 0 : static_cast<int>(payload.size()) + 2);
    bytes.insert(bytes.end(), payload.begin(), payload.end());
  }

 private:
  C3dProcessor processor_;
};

std::vector<std::uint8_t> payloadInt16(C3dProcessor p, int v) {
  Writer w(p);
  w.u8(2);
  w.u8(0);
  w.i16(v);
  w.u8(0);
  return w.bytes;
}
std::vector<std::uint8_t> payloadFloat(C3dProcessor p, float v) {
  Writer w(p);
  w.u8(4);
  w.u8(0);
  w.f32(v);
  w.u8(0);
  return w.bytes;
}
std::vector<std::uint8_t> payloadStrings(const std::vector<std::string>& strings, int length) {
  Writer w(C3dProcessor::Intel);
  w.u8(-1);
  w.u8(2);
  w.u8(length);
  w.u8(static_cast<int>(strings.size()));
  for (const auto& s : strings)
    for (int i = 0; i < length; ++i) w.u8(i < static_cast<int>(s.size()) ? s[static_cast<std::size_t>(i)] : ' ');
  w.u8(0);
  return w.bytes;
}

std::vector<std::uint8_t> writeSynthetic(const SyntheticSpec& s) {
  const int points = static_cast<int>(s.frames.front().size());
  const int frames = static_cast<int>(s.frames.size());
  const double signed_scale = s.float_data ? -s.scale : s.scale;
  const int analog_values = s.analog_channels * s.analog_samples_per_frame;
  Writer w(s.processor);
  // Header.
  w.u8(2);
  w.u8(0x50);
  w.i16(points);
  w.i16(analog_values);
  if (s.trial_first_one_based > 0) {
    w.i16(65535);
    w.i16(65535);
  } else {
    w.i16(s.first_frame_one_based);
    w.i16(s.first_frame_one_based + frames - 1);
  }
  w.i16(10);
  w.f32(static_cast<float>(s.header_scale.value_or(signed_scale)));
  w.i16(s.data_start_float ? 0 : 3);  // data start block
  w.i16(s.analog_samples_per_frame);
  w.f32(static_cast<float>(s.header_rate.value_or(s.rate)));
  w.padTo(512);
  // Parameter section.
  w.u8(1);
  w.u8(0x50);
  w.u8(1);
  w.u8(83 + static_cast<int>(s.processor));
  const C3dProcessor p = s.processor;
  w.parameter(-1, "POINT", {0}, false);
  w.parameter(1, "USED", payloadInt16(p, s.declared_point_used >= 0 ? s.declared_point_used : points), false);
  if (s.write_point_scale) w.parameter(1, "SCALE", payloadFloat(p, static_cast<float>(signed_scale)), false);
  w.parameter(1, "RATE", payloadFloat(p, static_cast<float>(s.rate)), false);
  w.parameter(1, "DATA_START", s.data_start_float ? payloadFloat(p, *s.data_start_float) : payloadInt16(p, 3), false);
  w.parameter(1, "FRAMES", payloadInt16(p, frames), false);
  w.parameter(1, "LABELS", payloadStrings(s.labels, 8), false);
  w.parameter(1, "UNITS", payloadStrings({s.units}, 4), false);
  w.parameter(-2, "ANALOG", {0}, false);
  const bool trial = s.trial_first_one_based > 0;
  w.parameter(2, "USED", payloadInt16(p, s.analog_channels), !trial);
  if (trial) {
    auto field = [&](std::int64_t v) {
      Writer f(p);
      f.u8(2);
      f.u8(1);
      f.u8(2);
      f.i16(static_cast<int>(v & 0xFFFF));
      f.i16(static_cast<int>(v >> 16));
      f.u8(0);
      return f.bytes;
    };
    w.parameter(-3, "TRIAL", {0}, false);
    w.parameter(3, "ACTUAL_START_FIELD", field(s.trial_first_one_based), false);
    w.parameter(3, "ACTUAL_END_FIELD", field(s.trial_first_one_based + frames - 1), true);
  }
  w.padTo(1024);
  // Data: points, then analog values (a pattern a mis-skip would expose).
  for (int f = 0; f < frames; ++f) {
    for (const auto& pt : s.frames[static_cast<std::size_t>(f)]) {
      if (s.float_data) {
        w.f32(static_cast<float>(pt.x));
        w.f32(static_cast<float>(pt.y));
        w.f32(static_cast<float>(pt.z));
        w.f32(static_cast<float>(pt.residual_word));
      } else {
        w.i16(static_cast<int>(pt.x));
        w.i16(static_cast<int>(pt.y));
        w.i16(static_cast<int>(pt.z));
        w.i16(pt.residual_word);
      }
    }
    for (int a = 0; a < analog_values; ++a) {
      if (s.float_data)
        w.f32(-12345.0f);
      else
        w.i16(-12345);
    }
  }
  return w.bytes;
}

// 2 points, 3 frames; point 1 (TOE) is invalid in frame 1.
SyntheticSpec smallSpec(C3dProcessor processor, bool float_data) {
  SyntheticSpec s;
  s.processor = processor;
  s.float_data = float_data;
  for (int f = 0; f < 3; ++f) {
    std::vector<SyntheticPoint> frame;
    for (int i = 0; i < 2; ++i) {
      // Integer data stores counts of |scale| mm; float data stores millimetres.
      const double k = float_data ? s.scale : 1.0;
      const int residual = (f == 1 && i == 1) ? -1 : ((i + 1) << 8) | (4 + f);
      frame.push_back({k * (10 * f + i + 1), k * -(20 * f + i), k * (300 + f), residual});
    }
    s.frames.push_back(frame);
  }
  return s;
}

void checkSmall(const C3dFile& c3d, C3dProcessor processor, bool float_data) {
  EXPECT_EQ(c3d.processor, processor);
  EXPECT_EQ(c3d.point_count, 2);
  EXPECT_EQ(c3d.frame_count, 3);
  EXPECT_EQ(c3d.declared_frame_count, 3);
  EXPECT_EQ(c3d.first_frame, 4);
  EXPECT_EQ(c3d.last_frame, 6);
  EXPECT_EQ(c3d.float_data, float_data);
  EXPECT_DOUBLE_EQ(c3d.scale_factor, float_data ? -0.5 : 0.5);
  EXPECT_DOUBLE_EQ(c3d.point_rate_hz, 50.0);
  EXPECT_EQ(c3d.analog_channel_count, 2);
  EXPECT_EQ(c3d.analog_samples_per_frame, 2);
  EXPECT_DOUBLE_EQ(c3d.analog_rate_hz, 100.0);
  EXPECT_EQ(c3d.max_interpolation_gap, 10);
  EXPECT_EQ(c3d.data_start_byte, 1024);
  EXPECT_EQ(c3d.point_units, "mm");
  ASSERT_EQ(c3d.point_labels, (std::vector<std::string>{"HEAD", "TOE"}));

  const MarkerRecording& m = c3d.markers;
  EXPECT_EQ(m.source, "synthetic.c3d");
  EXPECT_EQ(m.marker_names, c3d.point_labels);
  EXPECT_EQ(m.frameCount(), 3);
  EXPECT_EQ(m.markerCount(), 2);
  EXPECT_DOUBLE_EQ(m.rate_hz, 50.0);
  EXPECT_EQ(m.first_frame, 4);
  for (int f = 0; f < 3; ++f) {
    for (int i = 0; i < 2; ++i) {
      const std::size_t k = static_cast<std::size_t>(f * 2 + i);
      if (f == 1 && i == 1) {
        EXPECT_FALSE(m.isValid(f, i));
        EXPECT_FLOAT_EQ(c3d.residuals[k], -1.0f);
        EXPECT_EQ(c3d.camera_masks[k], 0);
        continue;
      }
      ASSERT_TRUE(m.isValid(f, i)) << f << " " << i;
      // 0.5 mm per count, 1e-3 m per mm.
      EXPECT_NEAR(m.at(f, i).x(), 0.5e-3 * (10 * f + i + 1), 1e-12);
      EXPECT_NEAR(m.at(f, i).y(), 0.5e-3 * -(20 * f + i), 1e-12);
      EXPECT_NEAR(m.at(f, i).z(), 0.5e-3 * (300 + f), 1e-12);
      EXPECT_FLOAT_EQ(c3d.residuals[k], 0.5f * static_cast<float>(4 + f));
      EXPECT_EQ(c3d.camera_masks[k], i + 1);
    }
  }
  const C3dParameter* frames = c3d.parameter("point", "frames");
  ASSERT_NE(frames, nullptr);
  EXPECT_EQ(frames->type, 2);
  EXPECT_EQ(frames->numbers(), std::vector<double>{3.0});
  const C3dParameter* analog_used = c3d.parameter("ANALOG", "USED");
  ASSERT_NE(analog_used, nullptr);
  EXPECT_EQ(analog_used->group, "ANALOG");
  EXPECT_EQ(analog_used->numbers(), std::vector<double>{2.0});
  EXPECT_EQ(c3d.parameter("ANALOG", "NOPE"), nullptr);
}

TEST(C3dSynthetic, IntelIntegerRoundTrip) {
  const auto bytes = writeSynthetic(smallSpec(C3dProcessor::Intel, false));
  checkSmall(parseC3d(bytes, "synthetic.c3d"), C3dProcessor::Intel, false);
}

TEST(C3dSynthetic, IntelFloatRoundTrip) {
  const auto bytes = writeSynthetic(smallSpec(C3dProcessor::Intel, true));
  checkSmall(parseC3d(bytes, "synthetic.c3d"), C3dProcessor::Intel, true);
}

TEST(C3dSynthetic, MipsBigEndianRoundTrip) {
  checkSmall(parseC3d(writeSynthetic(smallSpec(C3dProcessor::Mips, false)), "synthetic.c3d"), C3dProcessor::Mips,
             false);
  checkSmall(parseC3d(writeSynthetic(smallSpec(C3dProcessor::Mips, true)), "synthetic.c3d"), C3dProcessor::Mips, true);
}

TEST(C3dSynthetic, DecVaxFloatRoundTrip) {
  checkSmall(parseC3d(writeSynthetic(smallSpec(C3dProcessor::Dec, false)), "synthetic.c3d"), C3dProcessor::Dec, false);
  checkSmall(parseC3d(writeSynthetic(smallSpec(C3dProcessor::Dec, true)), "synthetic.c3d"), C3dProcessor::Dec, true);
}

TEST(C3dSynthetic, ZeroCoordinatesWithZeroResidualAreGaps) {
  auto spec = smallSpec(C3dProcessor::Intel, false);
  spec.frames[2][0] = {0, 0, 0, 0};
  spec.frames[2][1] = {0, 0, 0, 0x0100};  // seen by a camera: a real sample at the origin
  const C3dFile c3d = parseC3d(writeSynthetic(spec), "synthetic.c3d");
  EXPECT_FALSE(c3d.markers.isValid(2, 0));
  EXPECT_TRUE(c3d.markers.isValid(2, 1));
  EXPECT_EQ(c3d.markers.at(2, 1), Vec3::Zero());
}

TEST(C3dSynthetic, LongTrialsUseTrialActualFields) {
  for (C3dProcessor processor : {C3dProcessor::Intel, C3dProcessor::Mips}) {
    auto spec = smallSpec(processor, true);
    spec.trial_first_one_based = 100001;  // beyond 16 bits
    const C3dFile c3d = parseC3d(writeSynthetic(spec), "synthetic.c3d");
    EXPECT_EQ(c3d.first_frame, 100000);
    EXPECT_EQ(c3d.last_frame, 100002);
    EXPECT_EQ(c3d.frame_count, 3);
    EXPECT_EQ(c3d.markers.first_frame, 100000);
    EXPECT_NEAR(c3d.markers.at(2, 1).x(), 0.5e-3 * 22, 1e-12);
  }
}

// POINT:SCALE and POINT:RATE take precedence over the header's words 4-5 and
// 11-12 when both are present and disagree; the header's scale is the fallback
// when the parameter is absent. A header of another magnitude and of the other
// sign (float data) must change nothing.
TEST(C3dSynthetic, Issue14Case12_PointScaleAndRateParametersTakePrecedenceOverTheHeader) {
  for (const bool float_data : {false, true}) {
    SCOPED_TRACE(float_data ? "float data" : "integer data");
    for (const double header_scale : {2.0, -2.0, 0.125, -0.125}) {
      SCOPED_TRACE(header_scale);
      auto spec = smallSpec(C3dProcessor::Intel, float_data);
      spec.header_scale = header_scale;
      spec.header_rate = 200.0;
      const C3dFile c3d = parseC3d(writeSynthetic(spec), "synthetic.c3d");
      checkSmall(c3d, C3dProcessor::Intel, float_data);  // scale +-0.5, 50 Hz and every coordinate
    }
  }
  // Without POINT:SCALE the header's scale applies: 0.25 mm per count instead of 0.5.
  auto spec = smallSpec(C3dProcessor::Intel, false);
  spec.write_point_scale = false;
  spec.header_scale = 0.25;
  const C3dFile c3d = parseC3d(writeSynthetic(spec), "synthetic.c3d");
  EXPECT_DOUBLE_EQ(c3d.scale_factor, 0.25);
  EXPECT_FALSE(c3d.float_data);
  EXPECT_NEAR(c3d.markers.at(2, 1).x(), 0.25e-3 * 22, 1e-12);
}

TEST(C3dSynthetic, UnitsAreConvertedToMetres) {
  auto spec = smallSpec(C3dProcessor::Intel, true);
  spec.units = "cm";
  const C3dFile c3d = parseC3d(writeSynthetic(spec), "synthetic.c3d");
  EXPECT_EQ(c3d.point_units, "cm");
  EXPECT_NEAR(c3d.markers.at(0, 0).z(), 0.5e-2 * 300, 1e-12);

  spec.units = "kg";
  const std::string message = parseError(writeSynthetic(spec), "synthetic.c3d");
  EXPECT_NE(message.find("synthetic.c3d"), std::string::npos) << message;
  EXPECT_NE(message.find("'kg'"), std::string::npos) << message;
}

TEST(C3dSynthetic, PointCountMismatchIsAnError) {
  auto spec = smallSpec(C3dProcessor::Intel, false);
  spec.declared_point_used = 3;
  const std::string message = parseError(writeSynthetic(spec), "synthetic.c3d");
  EXPECT_NE(message.find("synthetic.c3d: byte "), std::string::npos) << message;
  EXPECT_NE(message.find("point count mismatch"), std::string::npos) << message;
}

TEST(C3dSynthetic, DataSectionBeyondTheFileIsAnError) {
  auto bytes = writeSynthetic(smallSpec(C3dProcessor::Intel, false));
  bytes[16] = 200;  // data start block 200: byte 101888
  const std::string message = parseError(bytes, "synthetic.c3d");
  EXPECT_NE(message.find("synthetic.c3d: byte 16: data section at block 200"), std::string::npos) << message;
}

TEST(C3dSynthetic, DataStartParameterIsUsedWhenTheHeaderWordIsZero) {
  auto spec = smallSpec(C3dProcessor::Intel, false);
  spec.data_start_float = 3.0f;
  checkSmall(parseC3d(writeSynthetic(spec), "synthetic.c3d"), C3dProcessor::Intel, false);
}

// Found by fuzzing in CI: a negative POINT:DATA_START was converted to an
// unsigned block number (undefined behaviour) instead of being refused.
TEST(C3dSynthetic, DataStartParameterThatIsNoBlockNumberIsRefused) {
  for (const float block : {-26360.0f, 2.5f, 1e30f, std::numeric_limits<float>::quiet_NaN()}) {
    SCOPED_TRACE(block);
    auto spec = smallSpec(C3dProcessor::Intel, false);
    spec.data_start_float = block;
    const std::string message = parseError(writeSynthetic(spec), "synthetic.c3d");
    EXPECT_NE(message.find("synthetic.c3d: byte "), std::string::npos) << message;
    EXPECT_NE(message.find("POINT:DATA_START is "), std::string::npos) << message;
    EXPECT_NE(message.find("expected a whole block number from 2 to 65535"), std::string::npos) << message;
  }
}

TEST(C3dSynthetic, HugeDimensionsAreRejectedBeforeAllocating) {
  // Turn POINT:LABELS (dims [8, 2]) into dims [255, 255]: 65025 bytes in a 1.1 kB file.
  auto bytes = writeSynthetic(smallSpec(C3dProcessor::Intel, false));
  const std::string key = "LABELS";
  auto it = std::search(bytes.begin(), bytes.end(), key.begin(), key.end());
  ASSERT_NE(it, bytes.end());
  const auto dims = static_cast<std::size_t>(it - bytes.begin()) + key.size() + 4;  // after offset, type, count
  bytes[dims] = 255;
  bytes[dims + 1] = 255;
  const std::string message = parseError(bytes, "synthetic.c3d");
  EXPECT_NE(message.find("synthetic.c3d: byte "), std::string::npos) << message;
  EXPECT_NE(message.find("dimension product too large"), std::string::npos) << message;
}

// POINT:RATE of 1e30 Hz (or none at all) put every frame at time zero.
TEST(C3dSynthetic, Issue14Case09_ImplausiblePointRateIsRefused) {
  for (const double rate : {1e30, 0.0, -50.0, 2e5}) {
    SCOPED_TRACE(rate);
    auto spec = smallSpec(C3dProcessor::Intel, false);
    spec.rate = rate;
    const std::string message = parseError(writeSynthetic(spec), "synthetic.c3d");
    EXPECT_NE(message.find("synthetic.c3d: byte "), std::string::npos) << message;
    EXPECT_NE(message.find("point frame rate (POINT:RATE)"), std::string::npos) << message;
    EXPECT_NE(message.find("expected a number in (0, 100000] Hz"), std::string::npos) << message;
  }
}

TEST(C3dSynthetic, BadProcessorAndParameterTypeAreErrors) {
  auto bytes = writeSynthetic(smallSpec(C3dProcessor::Intel, false));
  bytes[512 + 3] = 99;
  EXPECT_NE(parseError(bytes, "s.c3d").find("s.c3d: byte 515: processor type 99"), std::string::npos);

  bytes = writeSynthetic(smallSpec(C3dProcessor::Intel, false));
  const std::string key = "RATE";
  auto it = std::search(bytes.begin() + 512, bytes.end(), key.begin(), key.end());
  bytes[static_cast<std::size_t>(it - bytes.begin()) + key.size() + 2] = 3;  // type 3 does not exist
  EXPECT_NE(parseError(bytes, "s.c3d").find("has type 3"), std::string::npos) << parseError(bytes, "s.c3d");
}

// ---------------------------------------------------------------------------
// Real files.

TEST(C3dQualisys, HeaderParametersAndMarkers) {
  STEWART_REQUIRE_SHARED_DATA();
  const C3dFile c3d = readC3d(qualisysPath());
  EXPECT_EQ(c3d.processor, C3dProcessor::Intel);
  EXPECT_EQ(c3d.point_count, 55);
  EXPECT_DOUBLE_EQ(c3d.point_rate_hz, 200.0);
  EXPECT_EQ(c3d.frame_count, 340);
  EXPECT_EQ(c3d.declared_frame_count, 340);
  EXPECT_EQ(c3d.first_frame, 704);  // header: 705..1044, one-based
  EXPECT_EQ(c3d.last_frame, 1043);
  EXPECT_TRUE(c3d.float_data);
  EXPECT_NEAR(c3d.scale_factor, -0.0762, 1e-4);
  EXPECT_EQ(c3d.analog_channel_count, 69);
  EXPECT_EQ(c3d.analog_samples_per_frame, 10);
  EXPECT_DOUBLE_EQ(c3d.analog_rate_hz, 2000.0);
  EXPECT_EQ(c3d.max_interpolation_gap, 10);
  EXPECT_EQ(c3d.data_start_byte, 28 * 512);
  EXPECT_EQ(c3d.point_units, "mm");
  ASSERT_EQ(c3d.point_labels.size(), 55u);
  EXPECT_EQ(c3d.point_labels.front(), "L_IAS");
  EXPECT_EQ(c3d.point_labels.back(), "R_SAJ");

  const C3dParameter* company = c3d.parameter("MANUFACTURER", "COMPANY");
  ASSERT_NE(company, nullptr);
  EXPECT_EQ(company->strings(), std::vector<std::string>{"Qualisys"});
  const C3dParameter* version = c3d.parameter("MANUFACTURER", "VERSION");
  ASSERT_NE(version, nullptr);
  EXPECT_EQ(version->numbers(), (std::vector<double>{2, 17, 3720}));
  const C3dParameter* corners = c3d.parameter("FORCE_PLATFORM", "CORNERS");
  ASSERT_NE(corners, nullptr);
  EXPECT_EQ(corners->dimensions, (std::vector<int>{3, 4, 2}));
  EXPECT_EQ(corners->elementCount(), 24u);
  EXPECT_NEAR(corners->numbers()[0], 508.0, 1e-3);
  const C3dParameter* events = c3d.parameter("EVENT", "LABELS");
  ASSERT_NE(events, nullptr);
  EXPECT_EQ(events->strings(), (std::vector<std::string>{"LHS", "RTO", "RHS", "LTO", "LHS", "RTO", "RHS"}));
  ASSERT_NE(c3d.parameter("PROCESSING", "Cropped Measurement Start Frame"), nullptr);
  EXPECT_DOUBLE_EQ(c3d.parameter("PROCESSING", "Cropped Measurement Start Frame")->numbers().at(0), 705.0);

  const MarkerRecording& m = c3d.markers;
  EXPECT_EQ(m.frameCount(), 340);
  EXPECT_EQ(m.markerCount(), 55);
  EXPECT_EQ(m.first_frame, 704);
  EXPECT_DOUBLE_EQ(m.rate_hz, 200.0);
  // First sample of L_IAS as stored (mm, float32), now in metres.
  EXPECT_NEAR(m.at(0, 0).x(), -0.22012261962890625, 1e-9);
  EXPECT_NEAR(m.at(0, 0).y(), 0.3064248046875, 1e-9);
  EXPECT_NEAR(m.at(0, 0).z(), 0.8463361206054688, 1e-9);
  EXPECT_NEAR(c3d.residuals[0], 19 * 0.07623225f, 1e-5);   // residual word 19 times |scale|
  EXPECT_NEAR(m.at(339, 1).x(), 2.099202392578125, 1e-9);  // L_IPS at the last frame
  EXPECT_NEAR(m.at(339, 1).z(), 0.8830440063476562, 1e-9);
  int valid = 0;
  for (int f = 0; f < m.frameCount(); ++f)
    for (int i = 0; i < m.markerCount(); ++i) {
      if (!m.isValid(f, i)) continue;
      ++valid;
      ASSERT_TRUE(m.at(f, i).allFinite());
      ASSERT_LT(m.at(f, i).norm(), 5.0) << f << " " << i;  // a lab, in metres
    }
  EXPECT_GT(valid, 340 * 55 * 9 / 10);
}

// PROVENANCE.md calls the Optotrak sample "integer data with scale -7.866". The
// file says otherwise and this reader follows the plain rule: POINT:SCALE (and
// the header's words 7-8) is -7.866, and a negative scale means float data. The
// bytes agree: from the data start (block 8, byte 3584) to the end of the file
// there are exactly 25056 = 29 * 864 bytes, 864 = 54 points * 4 floats * 4 bytes,
// and the floats decode as millimetres with residual words such as 383.0.
// (As int16, 54 * 8 = 432 bytes a frame would give 58 frames.) The header and
// POINT:FRAMES declare 1149 frames (one-based 1..1149), but only 29 are written;
// the data end on a frame boundary, so the reader reads those 29 and keeps
// 1149 in declared_frame_count.
TEST(C3dOptotrak, HeaderParametersAndMarkers) {
  STEWART_REQUIRE_SHARED_DATA();
  const C3dFile c3d = readC3d(optotrakPath());
  EXPECT_EQ(c3d.processor, C3dProcessor::Intel);
  EXPECT_EQ(c3d.point_count, 54);
  EXPECT_DOUBLE_EQ(c3d.point_rate_hz, 30.0);
  EXPECT_EQ(c3d.frame_count, 29);
  EXPECT_EQ(c3d.declared_frame_count, 1149);
  EXPECT_EQ(c3d.first_frame, 0);
  EXPECT_EQ(c3d.last_frame, 28);
  EXPECT_NEAR(c3d.scale_factor, -7.866, 1e-3);
  EXPECT_TRUE(c3d.float_data);
  EXPECT_EQ(c3d.analog_channel_count, 0);
  EXPECT_EQ(c3d.data_start_byte, 7 * 512);
  EXPECT_EQ(c3d.point_units, "mm");
  ASSERT_EQ(c3d.point_labels.size(), 54u);
  EXPECT_EQ(c3d.point_labels.front(), "Marker_1");
  EXPECT_EQ(c3d.point_labels.back(), "Marker_54");
  const C3dParameter* labels = c3d.parameter("POINT", "LABELS");
  ASSERT_NE(labels, nullptr);
  EXPECT_EQ(labels->dimensions, (std::vector<int>{40, 54}));
  const C3dParameter* descriptions = c3d.parameter("POINT", "DESCRIPTIONS");
  ASSERT_NE(descriptions, nullptr);
  EXPECT_EQ(descriptions->strings(), std::vector<std::string>(54, ""));  // dims [0, 54]

  const MarkerRecording& m = c3d.markers;
  EXPECT_EQ(m.frameCount(), 29);
  EXPECT_EQ(m.markerCount(), 54);
  EXPECT_DOUBLE_EQ(m.rate_hz, 30.0);
  EXPECT_NEAR(m.at(0, 0).x(), 0.3263137512207031, 1e-9);
  EXPECT_NEAR(m.at(0, 0).y(), 0.3286311340332031, 1e-9);
  EXPECT_NEAR(m.at(0, 0).z(), -0.3661706237792969, 1e-9);
  EXPECT_EQ(c3d.camera_masks[0], 1);  // residual word 383 = 0x017F
  EXPECT_NEAR(c3d.residuals[0], 127 * 7.8661418f, 1e-3);
  EXPECT_NEAR(m.at(28, 53).x(), 1.22337255859375, 1e-9);
  int invalid = 0;
  for (int f = 0; f < m.frameCount(); ++f)
    for (int i = 0; i < m.markerCount(); ++i) {
      if (!m.isValid(f, i)) {
        ++invalid;
        continue;
      }
      ASSERT_TRUE(m.at(f, i).allFinite());
      ASSERT_LT(m.at(f, i).norm(), 5.0);
    }
  EXPECT_EQ(invalid, 59);  // samples with a negative residual in the file
}

TEST(C3dMalformed, TruncatedCopiesThrowNamingFileAndByte) {
  STEWART_REQUIRE_SHARED_DATA();
  const auto bytes = readBytes(qualisysPath());
  ASSERT_EQ(bytes.size(), 1252352u);
  const std::size_t data_start = 28 * 512, frame_bytes = 55 * 16 + 690 * 4;
  const std::vector<std::size_t> cuts{0,
                                      1,
                                      300,
                                      511,
                                      512,
                                      515,
                                      516,
                                      600,
                                      1000,
                                      5000,
                                      9000,
                                      14000,
                                      data_start,
                                      data_start + 100,
                                      data_start + 12 * frame_bytes + 7,
                                      data_start + 339 * frame_bytes + frame_bytes - 1};
  for (std::size_t cut : cuts) {
    const std::vector<std::uint8_t> part(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(cut));
    const std::string message = parseError(part, "cut.c3d");
    EXPECT_EQ(message.rfind("cut.c3d: byte ", 0), 0u) << "cut at " << cut << ": " << message;
  }
  // A cut inside frame 13 reports where that frame starts and what it needs.
  const std::vector<std::uint8_t> part(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(13000 + data_start));
  EXPECT_EQ(parseError(part, "cut.c3d"),
            "cut.c3d: byte " + std::to_string(data_start + 3 * frame_bytes) +
                ": truncated point data: frame 4 of 340 needs 3640 bytes, file ends at byte " +
                std::to_string(13000 + data_start));
  // Every cut through the header and the parameter section throws InputError.
  for (std::size_t cut = 0; cut < data_start + 64; cut += 37) {
    const std::vector<std::uint8_t> head(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(cut));
    EXPECT_NE(parseError(head, "cut.c3d").find("cut.c3d: byte "), std::string::npos) << "cut at " << cut;
  }
}

TEST(C3dMalformed, ACutOnAFrameBoundaryReadsTheWholeFrames) {
  STEWART_REQUIRE_SHARED_DATA();
  // The same rule that reads the Optotrak sample: the data end exactly after frame 100.
  const auto bytes = readBytes(qualisysPath());
  const std::size_t end = 28 * 512 + 100 * (55 * 16 + 690 * 4);
  const C3dFile c3d = parseC3d(std::span(bytes).first(end), "cut.c3d");
  EXPECT_EQ(c3d.frame_count, 100);
  EXPECT_EQ(c3d.declared_frame_count, 340);
  EXPECT_EQ(c3d.markers.frameCount(), 100);
}

TEST(C3dMalformed, CorruptKeyAndParameterPointer) {
  STEWART_REQUIRE_SHARED_DATA();
  auto bytes = readBytes(optotrakPath());
  bytes[1] = 0x51;
  EXPECT_EQ(parseError(bytes, "bad.c3d"),
            "bad.c3d: byte 1: header key byte is 0x51, expected 0x50 (the C3D signature)");

  bytes = readBytes(optotrakPath());
  bytes[0] = 0xFF;  // block 255 starts at byte 254 * 512 = 130048 in a 28640-byte file
  EXPECT_EQ(parseError(bytes, "bad.c3d"),
            "bad.c3d: byte 0: parameter section at block 255 (byte 130048) is beyond the file end at byte 28640");

  bytes = readBytes(optotrakPath());
  bytes[0] = 0;
  EXPECT_NE(parseError(bytes, "bad.c3d").find("bad.c3d: byte 0: parameter section block number is 0"),
            std::string::npos);
}

TEST(C3dMalformed, ReadC3dNamesTheFile) {
  const auto missing = std::filesystem::temp_directory_path() / "stewart_c3d_test_missing.c3d";
  try {
    readC3d(missing);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
}

// Random byte corruption of the header and parameters must either parse or
// throw InputError: never crash or read out of bounds.
TEST(C3dMalformed, RandomCorruptionNeverCrashes) {
  STEWART_REQUIRE_SHARED_DATA();
  const auto original = readBytes(optotrakPath());
  std::mt19937 rng(12345);
  std::uniform_int_distribution<std::size_t> where(0, 7 * 512 - 1);
  std::uniform_int_distribution<int> value(0, 255);
  int errors = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    auto bytes = original;
    for (int k = 0; k < 4; ++k) bytes[where(rng)] = static_cast<std::uint8_t>(value(rng));
    try {
      const C3dFile c3d = parseC3d(bytes, "fuzz.c3d");
      EXPECT_EQ(c3d.markers.positions.size(),
                static_cast<std::size_t>(c3d.frame_count) * static_cast<std::size_t>(c3d.point_count));
    } catch (const InputError& e) {
      ++errors;
      EXPECT_EQ(std::string(e.what()).rfind("fuzz.c3d", 0), 0u);
    }
  }
  EXPECT_GT(errors, 0);
}

}  // namespace
}  // namespace stewart
