#include "engine/core/resource_limits.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tests/test_support.hpp"

namespace stewart {
namespace {

using test::errorOf;
using ::testing::HasSubstr;

TEST(ResourceLimits, RefusalNamesThePlaceTheCountItsCostAndTheLimit) {
  EXPECT_EQ(errorOf([] {
              requireWithinLimit(trajectorySamples(), 1e8, "p.json: /trajectories/0/rate", "1e+06 Hz over 100 s",
                                 "; a lower rate gives fewer samples");
            }),
            "p.json: /trajectories/0/rate: 1e+06 Hz over 100 s is 1e8 samples (about 30 GB of poses and actuator "
            "states); expected at most 1e7 samples (about 3 GB of poses and actuator states); a lower rate gives "
            "fewer samples");
  // Time-only costs, and no request text.
  EXPECT_EQ(refusalText(assemblySeeds(), 1e9, ""),
            "1e9 seeds (about 1.9 h of seeded solves); expected at most 1e6 seeds (about 7 s of seeded solves)");
}

TEST(ResourceLimits, TheLimitItselfIsAcceptedNaNIsNot) {
  EXPECT_NO_THROW(requireWithinLimit(workspacePoints(), 1e7, "w", "r"));
  EXPECT_THAT(errorOf([] { requireWithinLimit(workspacePoints(), 1e7 + 1, "w", "r"); }),
              HasSubstr("w: r is 10000001 grid points"));  // not "1e7", which would read like the limit
  EXPECT_FALSE(ikPoses().accepts(std::nan("")));
  EXPECT_THAT(errorOf([] { requireWithinLimit(ikPoses(), std::nan(""), "t", "the table"); }),
              HasSubstr("t: the table is nan poses; expected at most 1e6 poses"));
}

TEST(ResourceLimits, FrameSizesNeedBothSidesInRangeAndFewEnoughPixels) {
  EXPECT_NO_THROW(requireFrameSize(3840, 2160, 4, "--size"));
  EXPECT_NO_THROW(requireFrameSize(4096, 4096, 16, "--size"));  // the pixel limit does not depend on msaa
  EXPECT_THAT(errorOf([] { requireFrameSize(15, 720, 4, "--size"); }),
              HasSubstr("--size: 15x720 pixels, expected width and height in 16..8192"));
  EXPECT_THAT(errorOf([] { requireFrameSize(8192, 8192, 1, "--size"); }),
              HasSubstr("--size: the frame is 6.7e7 pixels (about 1.3 GB of frame buffers at 1x multisampling)"));
}

TEST(ResourceLimits, ApproximationsReadAsAPersonWouldWriteThem) {
  EXPECT_EQ(approximateCount(120000), "120000");
  EXPECT_EQ(approximateCount(1.2e7), "1.2e7");
  EXPECT_EQ(approximateCount(9.96e7), "1e8");
  EXPECT_EQ(approximateCount(1003003001), "1e9");
  EXPECT_EQ(approximateBytes(350e6), "350 MB");
  EXPECT_EQ(approximateBytes(3e9), "3 GB");
  EXPECT_EQ(approximateBytes(512), "512 bytes");
  EXPECT_EQ(approximateDuration(0.0025), "2.5 ms");
  EXPECT_EQ(approximateDuration(40), "40 s");
  EXPECT_EQ(approximateDuration(9000), "2.5 h");
  EXPECT_EQ(approximateDuration(3e10), "951 years");
}

}  // namespace
}  // namespace stewart
