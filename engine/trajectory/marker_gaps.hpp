#pragma once
// Marker drop-outs: runs of frames where a marker has no sample (valid = 0).
// Short interior gaps are interpolated; long gaps, and gaps that touch the
// start or end of the recording, are errors the user has to resolve (trim the
// recording, choose other markers, or allow longer gaps).

#include <vector>

#include "engine/core/error.hpp"
#include "engine/trajectory/markers.hpp"

namespace stewart {

struct GapReport {
  struct Gap {
    int marker;       // marker index
    int first_frame;  // first missing frame, as an index into the recording (0 = its first frame)
    int last_frame;   // last missing frame (inclusive), likewise
    bool filled;      // true once interpolated
  };
  std::vector<Gap> gaps;  // ordered by marker (in the order given), then frame
};

// Every run of invalid frames of the given markers (an empty list means every
// marker), none filled. Throws InputError for a marker index out of range.
GapReport findGaps(const MarkerRecording& recording, const std::vector<int>& markers);

// Fills every interior gap of the given markers (an empty list means every
// marker) of at most `max_gap_frames` frames: cubic interpolation through the
// two valid samples on each side of the gap, or linear between the nearest
// valid samples where fewer are valid; filled samples are marked valid and
// reported with filled = true. Only original samples feed the interpolation.
// If any selected marker has a longer gap, or a gap at the start or end, the
// recording is left unchanged and InputError names the source, the marker, the
// frames (source frame numbers, first_frame included, and times in s where the
// rate is known) and the limit, e.g.
//   `<source>: marker "M03": frames 120..161 (1.20..1.61 s) missing, longer than
//    the 10 frames that may be interpolated`.
GapReport fillShortGaps(MarkerRecording& recording, const std::vector<int>& markers, int max_gap_frames);

}  // namespace stewart
