#include "engine/trajectory/c3d.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <utility>

#include "engine/core/error.hpp"
#include "engine/core/input_file.hpp"
#include "engine/core/text_number.hpp"

namespace stewart {

namespace {

constexpr std::uint64_t kBlockSize = 512;
constexpr std::uint8_t kHeaderKey = 0x50;

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string trimRight(std::string s) {
  while (!s.empty() &&
         (s.back() == ' ' || s.back() == '\0' || s.back() == '\t' || s.back() == '\r' || s.back() == '\n'))
    s.pop_back();
  return s;
}

std::string hexByte(unsigned v) {
  static const char* digits = "0123456789abcdef";
  std::string s = "0x";
  s += digits[(v >> 4) & 0xF];
  s += digits[v & 0xF];
  return s;
}

// VAX F-float, as DEC processors store it: two little-endian 16-bit words, the
// first holding sign, 8-bit exponent (bias 128) and the high mantissa bits, with
// a hidden leading 0.1 (binary). Exponent 0 is zero (or a reserved operand).
float vaxToFloat(const std::uint8_t* p) {
  const std::uint32_t hi = static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8);
  const std::uint32_t lo = static_cast<std::uint32_t>(p[2]) | (static_cast<std::uint32_t>(p[3]) << 8);
  const std::uint32_t bits = (hi << 16) | lo;
  const int exponent = static_cast<int>((bits >> 23) & 0xFF);
  if (exponent == 0) return (bits & 0x80000000u) ? std::numeric_limits<float>::quiet_NaN() : 0.0f;
  const double mantissa = 1.0 + static_cast<double>(bits & 0x7FFFFF) / 8388608.0;
  const double value = std::ldexp(mantissa, exponent - 129);
  return static_cast<float>((bits & 0x80000000u) ? -value : value);
}

// Bounds-checked access to the file's bytes in the file's processor format.
class ByteReader {
 public:
  ByteReader(std::span<const std::uint8_t> bytes, const std::string& source) : bytes_(bytes), source_(source) {}

  std::uint64_t size() const { return bytes_.size(); }
  void setProcessor(C3dProcessor p) { processor_ = p; }
  C3dProcessor processor() const { return processor_; }

  [[noreturn]] void fail(std::uint64_t offset, const std::string& what) const {
    throw InputError(source_ + ": byte " + std::to_string(offset) + ": " + what);
  }

  // Throws unless [offset, offset + n) lies inside the file.
  void need(std::uint64_t offset, std::uint64_t n, const std::string& what) const {
    if (offset > size() || n > size() - offset)
      fail(offset, "truncated " + what + ": needs " + std::to_string(n) + " bytes, file ends at byte " +
                       std::to_string(size()));
  }

  const std::uint8_t* at(std::uint64_t offset) const { return bytes_.data() + offset; }
  std::uint8_t u8(std::uint64_t offset) const { return bytes_[offset]; }
  std::int8_t i8(std::uint64_t offset) const { return static_cast<std::int8_t>(bytes_[offset]); }

  std::uint16_t u16(std::uint64_t offset) const {
    const std::uint16_t a = bytes_[offset], b = bytes_[offset + 1];
    return processor_ == C3dProcessor::Mips ? static_cast<std::uint16_t>((a << 8) | b)
                                            : static_cast<std::uint16_t>(a | (b << 8));
  }
  std::int16_t i16(std::uint64_t offset) const { return static_cast<std::int16_t>(u16(offset)); }

  float f32(std::uint64_t offset) const {
    const std::uint8_t* p = at(offset);
    if (processor_ == C3dProcessor::Dec) return vaxToFloat(p);
    std::uint32_t bits;
    if (processor_ == C3dProcessor::Mips)
      bits = (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | p[3];
    else
      bits =
          std::uint32_t{p[0]} | (std::uint32_t{p[1]} << 8) | (std::uint32_t{p[2]} << 16) | (std::uint32_t{p[3]} << 24);
    return std::bit_cast<float>(bits);
  }

 private:
  std::span<const std::uint8_t> bytes_;
  const std::string& source_;
  C3dProcessor processor_ = C3dProcessor::Intel;
};

void appendLe16(std::vector<std::uint8_t>& out, std::uint16_t v) {
  out.push_back(static_cast<std::uint8_t>(v & 0xFF));
  out.push_back(static_cast<std::uint8_t>(v >> 8));
}

void appendLeFloat(std::vector<std::uint8_t>& out, float f) {
  const auto bits = std::bit_cast<std::uint32_t>(f);
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>((bits >> (8 * i)) & 0xFF));
}

// Parameter section: records from `offset` until a zero name length, a zero
// offset-to-next, or the end of the file (which must not cut a record).
std::vector<C3dParameter> parseParameters(const ByteReader& in, std::uint64_t start) {
  std::vector<C3dParameter> parameters;
  std::vector<int> parameter_group_ids;
  std::vector<std::pair<int, std::string>> groups;  // id (positive) -> name

  std::uint64_t p = start;
  while (true) {
    in.need(p, 2, "parameter section: record header (name length, group id)");
    const int name_length_signed = in.i8(p);
    const int id = in.i8(p + 1);
    if (name_length_signed == 0) break;
    const auto name_length = static_cast<std::uint64_t>(std::abs(name_length_signed));
    in.need(p + 2, name_length, "parameter section: record name");
    std::string name(reinterpret_cast<const char*>(in.at(p + 2)), name_length);
    const std::uint64_t q = p + 2 + name_length;
    in.need(q, 2, "parameter section: offset to next record of '" + name + "'");
    const std::uint16_t next_offset = in.u16(q);

    if (id < 0) {
      in.need(q + 2, 1, "parameter section: description length of group '" + name + "'");
      const std::uint64_t desc_length = in.u8(q + 2);
      in.need(q + 3, desc_length, "parameter section: description of group '" + name + "'");
      groups.emplace_back(-id, trimRight(name));
    } else if (id > 0) {
      C3dParameter param;
      param.name = trimRight(name);
      param.locked = name_length_signed < 0;
      in.need(q + 2, 2, "parameter section: type and dimension count of parameter '" + name + "'");
      param.type = in.i8(q + 2);
      if (param.type != -1 && param.type != 1 && param.type != 2 && param.type != 4)
        in.fail(q + 2, "parameter '" + param.name + "' has type " + std::to_string(param.type) +
                           ", expected -1 (char), 1 (byte), 2 (int16) or 4 (float)");
      const std::uint64_t dimension_count = in.u8(q + 3);
      in.need(q + 4, dimension_count, "parameter section: dimensions of parameter '" + param.name + "'");
      std::uint64_t element_count = 1;
      const std::uint64_t element_size = static_cast<std::uint64_t>(std::abs(param.type));
      for (std::uint64_t d = 0; d < dimension_count; ++d) {
        const int dim = in.u8(q + 4 + d);
        param.dimensions.push_back(dim);
        element_count *= static_cast<std::uint64_t>(dim);
        // Each dimension is at most 255, so this check keeps the product from overflowing.
        if (element_count * element_size > in.size())
          in.fail(q + 4 + d, "parameter '" + param.name + "': dimension product too large (" +
                                 std::to_string(element_count * element_size) + " bytes at least), file has " +
                                 std::to_string(in.size()) + " bytes");
      }
      const std::uint64_t data_offset = q + 4 + dimension_count;
      const std::uint64_t data_bytes = element_count * element_size;
      in.need(data_offset, data_bytes, "parameter section: data of parameter '" + param.name + "'");
      param.data_offset = static_cast<std::int64_t>(data_offset);
      param.data.reserve(data_bytes);
      if (param.type == 2) {
        for (std::uint64_t i = 0; i < element_count; ++i) appendLe16(param.data, in.u16(data_offset + 2 * i));
      } else if (param.type == 4) {
        for (std::uint64_t i = 0; i < element_count; ++i) appendLeFloat(param.data, in.f32(data_offset + 4 * i));
      } else {
        param.data.assign(in.at(data_offset), in.at(data_offset) + data_bytes);
      }
      const std::uint64_t desc_at = data_offset + data_bytes;
      in.need(desc_at, 1, "parameter section: description length of parameter '" + param.name + "'");
      const std::uint64_t desc_length = in.u8(desc_at);
      in.need(desc_at + 1, desc_length, "parameter section: description of parameter '" + param.name + "'");
      param.description = trimRight(std::string(reinterpret_cast<const char*>(in.at(desc_at + 1)), desc_length));
      parameters.push_back(std::move(param));
      parameter_group_ids.push_back(id);
    }
    // id == 0 is not a valid record; its offset still says where the next one is.

    if (next_offset == 0) break;
    const std::uint64_t next = q + next_offset;
    if (next > in.size())
      in.fail(q, "offset to next parameter record after '" + trimRight(name) + "' points to byte " +
                     std::to_string(next) + ", beyond the file end at byte " + std::to_string(in.size()));
    p = next;
  }

  for (std::size_t i = 0; i < parameters.size(); ++i) {
    for (const auto& [gid, gname] : groups)
      if (gid == parameter_group_ids[i]) parameters[i].group = gname;
  }
  return parameters;
}

double firstNumber(const C3dParameter* p, double fallback) {
  if (p == nullptr) return fallback;
  const auto values = p->numbers();
  return values.empty() ? fallback : values.front();
}

// A 32-bit frame number from TRIAL:ACTUAL_START_FIELD / ACTUAL_END_FIELD: two
// int16 words, low word first.
std::int64_t trialField(const C3dParameter* p) {
  if (p == nullptr || p->type != 2 || p->data.size() < 4) return -1;
  const std::uint32_t lo = std::uint32_t{p->data[0]} | (std::uint32_t{p->data[1]} << 8);
  const std::uint32_t hi = std::uint32_t{p->data[2]} | (std::uint32_t{p->data[3]} << 8);
  return static_cast<std::int64_t>(lo | (hi << 16));
}

}  // namespace

std::size_t C3dParameter::elementCount() const {
  std::size_t n = 1;
  for (int d : dimensions) n *= static_cast<std::size_t>(d);
  return n;
}

std::vector<std::string> C3dParameter::strings() const {
  std::vector<std::string> out;
  if (type != -1) return out;
  if (dimensions.size() <= 1) {
    out.push_back(trimRight(std::string(data.begin(), data.end())));
    return out;
  }
  const auto length = static_cast<std::size_t>(dimensions[0]);
  std::size_t string_count = 1;
  for (std::size_t d = 1; d < dimensions.size(); ++d) string_count *= static_cast<std::size_t>(dimensions[d]);
  for (std::size_t i = 0; i < string_count; ++i) {
    const std::size_t begin = std::min(i * length, data.size());
    const std::size_t end = std::min(begin + length, data.size());
    out.push_back(trimRight(std::string(data.begin() + static_cast<std::ptrdiff_t>(begin),
                                        data.begin() + static_cast<std::ptrdiff_t>(end))));
  }
  return out;
}

std::vector<double> C3dParameter::numbers() const {
  std::vector<double> out;
  if (type == 1) {
    for (std::uint8_t b : data) out.push_back(b);
  } else if (type == 2) {
    for (std::size_t i = 0; i + 1 < data.size(); i += 2)
      out.push_back(static_cast<std::int16_t>(static_cast<std::uint16_t>(data[i] | (data[i + 1] << 8))));
  } else if (type == 4) {
    for (std::size_t i = 0; i + 3 < data.size(); i += 4) {
      const std::uint32_t bits = std::uint32_t{data[i]} | (std::uint32_t{data[i + 1]} << 8) |
                                 (std::uint32_t{data[i + 2]} << 16) | (std::uint32_t{data[i + 3]} << 24);
      out.push_back(std::bit_cast<float>(bits));
    }
  }
  return out;
}

const C3dParameter* C3dFile::parameter(const std::string& group, const std::string& name) const {
  const std::string g = upper(group), n = upper(name);
  for (const auto& p : parameters)
    if (upper(p.group) == g && upper(p.name) == n) return &p;
  return nullptr;
}

double c3dUnitToMetres(const std::string& unit, const std::string& source_name) {
  std::string u;
  for (char c : unit)
    if (c != ' ') u += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (u.empty() || u == "mm" || u == "millimeter" || u == "millimeters" || u == "millimetre" || u == "millimetres")
    return 1e-3;
  if (u == "cm" || u == "centimeter" || u == "centimeters" || u == "centimetre" || u == "centimetres") return 1e-2;
  if (u == "dm") return 0.1;
  if (u == "m" || u == "meter" || u == "meters" || u == "metre" || u == "metres") return 1.0;
  if (u == "in" || u == "inch" || u == "inches") return 0.0254;
  if (u == "ft" || u == "feet" || u == "foot") return 0.3048;
  throw InputError(source_name + ": POINT:UNITS: unit '" + unit +
                   "' is not a length unit this reader knows (mm, cm, dm, m, in, ft)");
}

C3dFile parseC3d(std::span<const std::uint8_t> bytes, const std::string& source_name) {
  ByteReader in(bytes, source_name);
  C3dFile file;
  file.source = source_name;

  // Header: the first 512 bytes. Bytes 0 and 1 are single bytes, readable before
  // the processor type (stored in the parameter section) is known.
  in.need(0, kBlockSize, "header");
  if (in.u8(1) != kHeaderKey)
    in.fail(1, "header key byte is " + hexByte(in.u8(1)) + ", expected 0x50 (the C3D signature)");
  const std::uint64_t parameter_block = in.u8(0);
  if (parameter_block < 2)
    in.fail(0, "parameter section block number is " + std::to_string(parameter_block) +
                   ", expected 2 or more (block 1 is the header)");
  const std::uint64_t parameter_start = (parameter_block - 1) * kBlockSize;
  if (parameter_start + 4 > in.size())
    in.fail(0, "parameter section at block " + std::to_string(parameter_block) + " (byte " +
                   std::to_string(parameter_start) + ") is beyond the file end at byte " + std::to_string(in.size()));
  const int processor_code = in.u8(parameter_start + 3);
  switch (processor_code) {
    case 84:
      file.processor = C3dProcessor::Intel;
      break;
    case 85:
      file.processor = C3dProcessor::Dec;
      break;
    case 86:
      file.processor = C3dProcessor::Mips;
      break;
    default:
      in.fail(parameter_start + 3,
              "processor type " + std::to_string(processor_code) + ", expected 84 (Intel), 85 (DEC) or 86 (MIPS)");
  }
  in.setProcessor(file.processor);

  // Header words (1-based word n is at byte 2 * (n - 1)).
  file.point_count = in.u16(2);
  const int analog_per_frame = in.u16(4);
  const std::int64_t header_first = in.u16(6);
  const std::int64_t header_last = in.u16(8);
  file.max_interpolation_gap = in.u16(10);
  const double header_scale = in.f32(12);
  const std::uint64_t header_data_block = in.u16(16);
  file.analog_samples_per_frame = in.u16(18);
  const double header_rate = in.f32(20);

  file.parameters = parseParameters(in, parameter_start + 4);

  if (const C3dParameter* used = file.parameter("POINT", "USED"); used != nullptr && !used->numbers().empty()) {
    const double raw = used->numbers().front();
    // An int16 count above 32767 reads as negative. A float is compared as it
    // is: converting one outside int's range to int would be undefined.
    const double value = used->type == 2 && raw < 0.0 ? raw + 65536.0 : raw;
    if (value != static_cast<double>(file.point_count)) {
      char text[32];
      std::snprintf(text, sizeof text, "%.10g", value);
      in.fail(static_cast<std::uint64_t>(used->data_offset), "point count mismatch: POINT:USED is " +
                                                                 std::string(text) + ", header word 2 is " +
                                                                 std::to_string(file.point_count));
    }
  }

  file.scale_factor = firstNumber(file.parameter("POINT", "SCALE"), header_scale);
  if (!std::isfinite(file.scale_factor)) in.fail(12, "point scale factor is not a finite number");
  file.float_data = file.scale_factor < 0.0;
  const C3dParameter* rate_parameter = file.parameter("POINT", "RATE");
  file.point_rate_hz = firstNumber(rate_parameter, header_rate);
  // Points need a rate to be placed in time; a file of analog data alone may state none.
  const bool rate_needed = file.point_count > 0;
  if (!std::isfinite(file.point_rate_hz) || file.point_rate_hz > kMaxMarkerRateHz ||
      (rate_needed ? !(file.point_rate_hz > 0.0) : file.point_rate_hz < 0.0)) {
    const bool from_parameter = rate_parameter != nullptr && !rate_parameter->numbers().empty();
    in.fail(from_parameter ? static_cast<std::uint64_t>(rate_parameter->data_offset) : 20,
            std::string("point frame rate (") + (from_parameter ? "POINT:RATE" : "header word 11") + ") " +
                numberText(file.point_rate_hz) + " Hz, expected a number in " + (rate_needed ? "(0" : "[0") + ", " +
                numberText(kMaxMarkerRateHz) + "] Hz");
  }

  // Analog layout: header word 3 is the number of analog values per point frame
  // (channels * samples per frame).
  if (file.analog_samples_per_frame > 0) {
    if (analog_per_frame % file.analog_samples_per_frame != 0)
      in.fail(4, "analog measurements per frame " + std::to_string(analog_per_frame) +
                     " is not a multiple of the analog samples per frame " +
                     std::to_string(file.analog_samples_per_frame) + " (header word 10)");
    file.analog_channel_count = analog_per_frame / file.analog_samples_per_frame;
  } else if (analog_per_frame != 0) {
    in.fail(18, "analog samples per frame is 0 but header word 3 says " + std::to_string(analog_per_frame) +
                    " analog measurements per frame");
  }
  file.analog_rate_hz =
      firstNumber(file.parameter("ANALOG", "RATE"), file.point_rate_hz * file.analog_samples_per_frame);
  if (file.analog_channel_count == 0 && file.parameter("ANALOG", "RATE") == nullptr) file.analog_rate_hz = 0.0;

  // Frame range: the header holds 16-bit one-based numbers; longer trials put
  // 32-bit ones in TRIAL:ACTUAL_START_FIELD / ACTUAL_END_FIELD.
  std::int64_t first_one_based = header_first;
  std::int64_t last_one_based = header_last;
  const std::int64_t trial_start = trialField(file.parameter("TRIAL", "ACTUAL_START_FIELD"));
  const std::int64_t trial_end = trialField(file.parameter("TRIAL", "ACTUAL_END_FIELD"));
  if (trial_start >= 1 && trial_end >= trial_start &&
      (header_last == 65535 || trial_end - trial_start > header_last - header_first)) {
    first_one_based = trial_start;
    last_one_based = trial_end;
  }
  if (first_one_based < 1) first_one_based = 1;  // some writers store 0; the first frame is then frame 0
  if (last_one_based + 1 < first_one_based)
    in.fail(8, "last frame " + std::to_string(last_one_based) + " is before first frame " +
                   std::to_string(first_one_based));
  file.first_frame = first_one_based - 1;
  file.declared_frame_count = last_one_based - first_one_based + 1;

  std::uint64_t data_block = header_data_block;
  if (data_block == 0) {
    const C3dParameter* data_start_parameter = file.parameter("POINT", "DATA_START");
    const double raw = firstNumber(data_start_parameter, 0.0);
    // An int16 block number above 32767 reads as negative. Anything else that
    // is not a whole block number is refused before converting: a negative or
    // huge double converted to an unsigned integer is undefined.
    const double block =
        data_start_parameter != nullptr && data_start_parameter->type == 2 && raw < 0.0 ? raw + 65536.0 : raw;
    if (!(block >= 0.0 && block <= 65535.0 && block == std::floor(block))) {
      char text[32];
      std::snprintf(text, sizeof text, "%.10g", raw);
      in.fail(static_cast<std::uint64_t>(data_start_parameter->data_offset),
              "POINT:DATA_START is " + std::string(text) + ", expected a whole block number from 2 to 65535");
    }
    data_block = static_cast<std::uint64_t>(block);
  }
  if (data_block < 2)
    in.fail(16, "data section block number is " + std::to_string(data_block) + ", expected 2 or more");
  const std::uint64_t data_start = (data_block - 1) * kBlockSize;
  if (data_start > in.size())
    in.fail(16, "data section at block " + std::to_string(data_block) + " (byte " + std::to_string(data_start) +
                    ") is beyond the file end at byte " + std::to_string(in.size()));
  if (data_start < parameter_start + 4)
    in.fail(16, "data section at block " + std::to_string(data_block) + " starts before the parameter section");
  file.data_start_byte = static_cast<std::int64_t>(data_start);

  // Units and labels.
  file.point_units = "mm";
  if (const C3dParameter* units = file.parameter("POINT", "UNITS"); units != nullptr) {
    for (const auto& s : units->strings())
      if (!s.empty()) {
        file.point_units = s;
        break;
      }
  }
  const double metres_per_unit = c3dUnitToMetres(file.point_units, source_name);
  std::vector<std::string> labels;
  for (int k = 1;; ++k) {
    const C3dParameter* p = file.parameter("POINT", k == 1 ? "LABELS" : "LABELS" + std::to_string(k));
    if (p == nullptr) break;
    for (auto& s : p->strings()) labels.push_back(std::move(s));
  }
  file.point_labels.resize(static_cast<std::size_t>(file.point_count));
  for (int i = 0; i < file.point_count; ++i) {
    const auto idx = static_cast<std::size_t>(i);
    if (idx < labels.size() && !labels[idx].empty()) {
      file.point_labels[idx] = labels[idx];
    } else {
      file.point_labels[idx] = "P";  // (built in two steps: g++ 12 warns falsely on "P" + to_string)
      file.point_labels[idx] += std::to_string(i + 1);
    }
  }

  // Frame layout: per frame, point_count * (x, y, z, residual word), then the
  // analog values, all int16 or all float.
  const std::uint64_t value_size = file.float_data ? 4 : 2;
  const std::uint64_t frame_bytes =
      (static_cast<std::uint64_t>(file.point_count) * 4 + static_cast<std::uint64_t>(analog_per_frame)) * value_size;
  const std::uint64_t available = in.size() - data_start;
  std::int64_t frames = file.declared_frame_count;
  if (frame_bytes > 0) {
    const std::uint64_t whole_frames = available / frame_bytes;
    if (static_cast<std::uint64_t>(frames) > whole_frames) {
      // A data section that ends exactly on a frame boundary is accepted as a
      // shorter trial (see declared_frame_count); anything else is a truncated file.
      if (whole_frames == 0 || available % frame_bytes != 0) {
        const std::uint64_t cut_frame_start = data_start + whole_frames * frame_bytes;
        in.fail(cut_frame_start, "truncated point data: frame " + std::to_string(whole_frames + 1) + " of " +
                                     std::to_string(frames) + " needs " + std::to_string(frame_bytes) +
                                     " bytes, file ends at byte " + std::to_string(in.size()));
      }
      frames = static_cast<std::int64_t>(whole_frames);
    }
  }
  if (frames > std::numeric_limits<int>::max()) in.fail(8, "frame count " + std::to_string(frames) + " is too large");
  file.frame_count = static_cast<int>(frames);
  file.last_frame = file.first_frame + file.frame_count - 1;

  MarkerRecording& rec = file.markers;
  rec.source = source_name;
  rec.marker_names = file.point_labels;
  rec.rate_hz = file.point_rate_hz;
  rec.first_frame = file.first_frame;
  const std::size_t samples = static_cast<std::size_t>(file.frame_count) * static_cast<std::size_t>(file.point_count);
  rec.positions.resize(samples);
  rec.valid.assign(samples, 0);
  file.residuals.assign(samples, -1.0f);
  file.camera_masks.assign(samples, 0);

  const double scale = std::abs(file.scale_factor);
  const double coordinate_scale = (file.float_data ? 1.0 : file.scale_factor) * metres_per_unit;
  std::size_t sample = 0;
  for (int f = 0; f < file.frame_count; ++f) {
    std::uint64_t at = data_start + static_cast<std::uint64_t>(f) * frame_bytes;
    for (int i = 0; i < file.point_count; ++i, ++sample, at += 4 * value_size) {
      double x, y, z;
      int residual_word;  // -1 (invalid) or the 16-bit camera mask / residual word
      if (file.float_data) {
        x = in.f32(at);
        y = in.f32(at + 4);
        z = in.f32(at + 8);
        const float r = in.f32(at + 12);
        // The float residual carries the same word as the integer format.
        residual_word = (std::isfinite(r) && r >= 0.0f && r < 65536.0f) ? static_cast<int>(r) : -1;
      } else {
        x = in.i16(at);
        y = in.i16(at + 2);
        z = in.i16(at + 4);
        residual_word = in.i16(at + 6);
      }
      const bool finite = std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
      const bool zero_gap = x == 0.0 && y == 0.0 && z == 0.0 && residual_word == 0;
      rec.positions[sample] = Vec3(x, y, z) * coordinate_scale;
      if (residual_word >= 0 && finite && !zero_gap) {
        rec.valid[sample] = 1;
        file.residuals[sample] = static_cast<float>((residual_word & 0xFF) * scale);
        file.camera_masks[sample] = static_cast<std::uint8_t>((residual_word >> 8) & 0xFF);
      }
    }
  }
  return file;
}

C3dFile readC3d(const std::filesystem::path& path) {
  const std::string bytes = readInputFile(path, "C3D file", kMaxRecordingFileBytes);
  return parseC3d({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()}, path.string());
}

}  // namespace stewart
