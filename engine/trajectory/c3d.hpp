#pragma once
// Reader for C3D motion-capture files (the public C3D format of c3d.org): the
// 512-byte header, the parameter section and the 3D point data, for all three
// processor formats (Intel, DEC/VAX, MIPS) and both storage formats (int16 and
// float). Analog samples are skipped over, not decoded.
//
// Every malformed input throws InputError with a message of the form
// "<file>: byte <offset>: <what was found>, <what was expected>". Sizes read from
// the file are checked against the file's size before anything is allocated.

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "engine/trajectory/markers.hpp"

namespace stewart {

enum class C3dProcessor { Intel = 1, Dec = 2, Mips = 3 };

// One entry of the parameter section, e.g. POINT:LABELS.
struct C3dParameter {
  std::string group;            // group name as in the file, e.g. "POINT"
  std::string name;             // parameter name, e.g. "LABELS"
  std::string description;      // free text from the file
  bool locked = false;          // the file marks it locked (negative name length)
  int type = 0;                 // -1 char, 1 byte, 2 int16, 4 float
  std::vector<int> dimensions;  // empty for a scalar; for char, dimensions[0] is the string length
  // The values, normalised to Intel layout whatever the file's processor:
  // int16 little-endian, float little-endian IEEE. Bytes and chars as in the file.
  std::vector<std::uint8_t> data;
  std::int64_t data_offset = 0;  // byte offset of the values in the file (for messages)

  // Number of elements (product of the dimensions; 1 for a scalar).
  std::size_t elementCount() const;
  // Char parameters: the strings along dimensions[0], trailing blanks and NULs
  // removed (dims [] or [n] give one string). Empty for other types.
  std::vector<std::string> strings() const;
  // Numeric parameters as doubles: bytes unsigned, int16 signed, float as is.
  // Empty for char parameters.
  std::vector<double> numbers() const;
};

struct C3dFile {
  std::string source;                            // the name the file was read under
  C3dProcessor processor = C3dProcessor::Intel;  // from the parameter section header (84, 85, 86)
  int point_count = 0;                           // header word 2 (must agree with POINT:USED)
  int analog_samples_per_frame = 0;              // header word 10
  int analog_channel_count = 0;                  // header word 3 / word 10
  double analog_rate_hz = 0.0;                   // ANALOG:RATE, else point rate * samples per frame
  std::int64_t first_frame = 0;                  // zero-based (the file stores one-based numbers)
  std::int64_t last_frame = -1;                  // zero-based, inclusive: first_frame + frame_count - 1
  int frame_count = 0;                           // frames actually read
  // Frames the header (or TRIAL:ACTUAL_START/END_FIELD) declares. It can exceed
  // frame_count only when the data section ends exactly on a frame boundary before
  // the declared end: some writers (the Optotrak sample) declare more frames than
  // they write. A file that ends inside a frame is an error.
  std::int64_t declared_frame_count = 0;
  int max_interpolation_gap = 0;          // header word 6
  double point_rate_hz = 0.0;             // POINT:RATE, else header words 11-12
  double scale_factor = 0.0;              // POINT:SCALE, else header words 7-8 (negative: float data)
  bool float_data = false;                // scale_factor < 0
  std::int64_t data_start_byte = 0;       // byte offset of the first frame
  std::string point_units;                // POINT:UNITS (first entry), "mm" when absent
  std::vector<std::string> point_labels;  // POINT:LABELS, LABELS2, ... ("Pnnn" where missing)
  std::vector<C3dParameter> parameters;   // in file order

  // Per sample (frame * point_count + point), as stored: the residual in
  // point_units (-1 where the sample is invalid) and the camera contribution mask.
  std::vector<float> residuals;
  std::vector<std::uint8_t> camera_masks;

  // Positions in metres, named by point_labels; a sample is invalid where the
  // residual is negative, where x = y = z = 0 with residual 0 (how writers before
  // the residual convention marked gaps), or where a coordinate is not finite.
  // rate_hz = point_rate_hz, first_frame as above.
  MarkerRecording markers;

  // The parameter GROUP:NAME (case-insensitive), or nullptr.
  const C3dParameter* parameter(const std::string& group, const std::string& name) const;
};

// Reads a C3D file. Throws InputError if it cannot be read or is malformed.
C3dFile readC3d(const std::filesystem::path& path);

// Parses C3D bytes already in memory; source_name is used in messages and as
// MarkerRecording::source. Throws InputError on malformed input.
C3dFile parseC3d(std::span<const std::uint8_t> bytes, const std::string& source_name);

// Metres per unit for a C3D unit string ("mm", "cm", "m", "in", ...); throws
// InputError naming source_name for an unknown unit.
double c3dUnitToMetres(const std::string& unit, const std::string& source_name);

}  // namespace stewart
