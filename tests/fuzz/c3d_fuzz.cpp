// Fuzz target of the C3D reader: bytes -> parseC3d (every size the file states
// is checked against the bytes there are), then the recording's checks.
//
//   build-fuzz/tests/fuzz_c3d_reader -max_total_time=30 CORPUS_DIR

#include "engine/trajectory/c3d.hpp"
#include "tests/fuzz/fuzz_targets.hpp"
#include "tests/fuzz/recording_checks.hpp"

namespace stewart::fuzz {

void c3dReader(Input data) {
  C3dFile file;
  try {
    file = parseC3d(data, "fuzz.c3d");
  } catch (const InputError&) {
    return;
  }
  if (file.frame_count < 0 || file.residuals.size() != file.camera_masks.size())
    throw FuzzFinding("c3d: frame count negative or residuals and camera masks differ in count");
  checkRecording(file.markers, "c3d");
}

}  // namespace stewart::fuzz
