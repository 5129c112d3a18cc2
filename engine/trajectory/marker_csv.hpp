#pragma once
// Marker CSV importers: plain CSV tables of `NAME X, NAME Y, NAME Z` column
// triplets, and Vicon Nexus CSV exports. The layout is detected from the first
// line. Positions are converted to metres; a missing sample (blank cell, NaN)
// has valid = 0 and its position set to NaN.
//
// Plain CSV:
//   - one header row: `NAME X, NAME Y, NAME Z` triplets in X, Y, Z order (the
//     separator between name and axis may be a space, '_', '.', ':' or '-');
//     other columns are ignored only if clearly frame or time columns (Frame,
//     Frame #, Sub Frame, Time, Time (s), t, Sample, Index, Field #), any other
//     column is an error;
//   - the file does not state its rate: MarkerCsvOptions::rate_hz must be > 0;
//     values are in MarkerCsvOptions::length_unit;
//   - tolerated: a UTF-8 BOM, CRLF line ends, trailing commas, blank lines,
//     spaces and double quotes around cells; rows of nothing but commas at the
//     end of the file are dropped (in the middle they are frames with no sample).
// Vicon Nexus CSV (first line `Trajectories`, `Devices`, `Model Outputs`,
// `Joints` or `Segments`): the Trajectories section is read wherever it is in
// the file: the rate line, the names row (`,,Subject:LASI,,,Subject:RASI,,,`),
// the `Frame,Sub Frame,X,Y,Z,...` row, the units row (`,,mm,mm,mm,...`), then
// data rows up to a blank line or the end of the file. Frames must be
// consecutive; Vicon numbers them from 1, so first_frame = first Frame - 1.
//   - the rate and the units come from the file: rate_hz = 0 takes the file's
//     rate, any other value must agree with it (else InputError);
//     length_unit is not used;
//   - marker_names have the `Subject:` prefix removed (`LASI`) unless that makes
//     two names equal, in which case every marker keeps its full name; the full
//     names and subjects are in MarkerCsvDetails.
// Every error is an InputError naming the file and, for content errors, the
// line (1-based), the column and the offending text, e.g.
//   `chest.csv: line 17, column "M03 Y": expected a number, got "1.2.3"`.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/error.hpp"
#include "engine/trajectory/markers.hpp"

namespace stewart {

struct MarkerCsvOptions {
  // Frames per second. Required (> 0) for a plain CSV, which does not state it;
  // for a Vicon file 0 means "as in the file" and any other value must agree.
  double rate_hz = 0.0;
  // Unit of the values of a plain CSV: "mm", "cm" or "m". Vicon files state theirs.
  std::string length_unit = "mm";
};

enum class MarkerCsvLayout { kPlain, kVicon };

// What the reader found besides the recording itself.
struct MarkerCsvDetails {
  MarkerCsvLayout layout = MarkerCsvLayout::kPlain;
  std::vector<std::string> full_names;       // per marker, as in the file (Vicon: "Subject:LASI")
  std::vector<std::string> subjects;         // per marker, the Vicon subject ("" if none or plain CSV)
  std::vector<std::string> ignored_columns;  // plain CSV: frame/time column headers skipped
  std::string file_length_unit;              // unit of the values in the file ("mm", "cm", "m")
  int missing_samples = 0;                   // (frame, marker) samples with valid = 0
};

// Reads a marker CSV file (plain or Vicon Nexus, detected automatically).
// `details`, if given, receives what the reader found (full names, layout, ...).
MarkerRecording readMarkerCsv(const std::filesystem::path& path, const MarkerCsvOptions& options = {},
                              MarkerCsvDetails* details = nullptr);

// Parses marker CSV text already in memory; `source_name` names it in errors
// and becomes the recording's `source`.
MarkerRecording parseMarkerCsv(std::string_view text, const std::string& source_name,
                               const MarkerCsvOptions& options = {}, MarkerCsvDetails* details = nullptr);

// The layout readMarkerCsv would use for this text (a BOM and blank lines skipped).
MarkerCsvLayout detectMarkerCsvLayout(std::string_view text);

}  // namespace stewart
