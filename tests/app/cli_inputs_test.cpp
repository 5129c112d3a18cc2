// Command-line values that cannot hurt the user (issue 14, cases 8 and 9):
// size-like options are refused with their cost before any work, numeric
// options take finite decimal numbers only, and FK never calls an impossible
// solve converged. Each refusal is exit 2 naming the option, the text given
// and what is expected.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/app/cli_support.hpp"

namespace {

using namespace stewart::test::cli;

struct Refusal {
  const char* label;
  std::vector<std::string> args;
  std::vector<std::string> expected_in_stderr;
};

void expectRefused(const std::vector<Refusal>& cases) {
  for (const Refusal& c : cases) {
    SCOPED_TRACE(c.label);
    const CliResult r = runCli(c.args);
    EXPECT_EQ(r.exit_code, 2) << "stdout: " << r.out << "\nstderr: " << r.err;
    for (const std::string& text : c.expected_in_stderr)
      EXPECT_NE(r.err.find(text), std::string::npos) << "stderr lacks '" << text << "': " << r.err;
  }
}

const std::string dlr = project("dlr_8dof.json").string();
const std::string organ = project("organ_breathing.json").string();

TEST(CliInputs, Issue14Case08_SizeLikeOptionsAreRefusedWithTheirCost) {
  const fs::path dir = scratchDir();
  expectRefused({
      {"a workspace of 1001 samples per axis",
       {"workspace", dlr, "--samples", "1001"},
       {"--samples: 1001 samples per axis of the hexapod platform is 1e9 grid points (about",
        "of inverse kinematics); expected at most 1e7 grid points"}},
      {"a billion FK seeds",
       {"fk", dlr, "--actuators", "1.9686 1.9686 1.9686 1.9686 1.9686 1.9686", "--all", "--seeds", "1000000000"},
       {"--seeds: 1e9 seeds (about", "of seeded solves); expected at most 1e6 seeds"}},
      {"an 8192 x 8192 render",
       {"render", dlr, "--source", "heave_sine", "--size", "8192x8192", "--out", (dir / "big.png").string()},
       {"--size 8192x8192: the frame is 6.7e7 pixels (about", "GB of frame buffers at 4x multisampling)",
        "expected at most 1.7e7 pixels"}},
      {"120 s simulated in 10 us steps",
       {"simulate", organ, "--source", "breathing_model", "--step", "1e-5"},
       {"120 s at a 1e-05 s step is 1.2e7 steps (about", "expected at most 5e6 steps"}},
  });
  EXPECT_FALSE(fs::exists(dir / "big.png"));
}

TEST(CliInputs, TheLiftMapsItsOneAxisAt1001Samples) {
  // The limit is on grid points: the lift's position map varies z alone.
  const CliResult r = runCli({"workspace", project("stewart_lift.json").string(), "--samples", "1001"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(CliInputs, Issue14Case09_NumericOptionsRejectNanInfinityHexAndNegativeCounts) {
  const fs::path dir = scratchDir();
  const std::string png = (dir / "frame.png").string();
  expectRefused({
      {"--trail nan", {"render", dlr, "--trail", "nan", "--out", png}, {"--trail: got \"nan\", expected a decimal"}},
      {"--trail inf", {"render", dlr, "--trail", "inf", "--out", png}, {"--trail: got \"inf\""}},
      {"--payload-mass nan", {"simulate", dlr, "--payload-mass", "nan"}, {"--payload-mass: got \"nan\""}},
      {"--drift-tolerance nan", {"simulate", dlr, "--drift-tolerance", "nan"}, {"--drift-tolerance: got \"nan\""}},
      {"--drift-tolerance 1e300", {"simulate", dlr, "--drift-tolerance", "1e300"}, {"in (0, 0.1] (m)"}},
      {"--frames -1", {"gui", "--headless", "--frames", "-1"}, {"--frames: got \"-1\", expected a whole number"}},
      {"--seeds 0x10", {"fk", dlr, "--actuators", "2 2 2 2 2 2", "--seeds", "0x10"}, {"--seeds: got \"0x10\""}},
      {"--seeds 2.5", {"fk", dlr, "--actuators", "2 2 2 2 2 2", "--seeds", "2.5"}, {"--seeds: got \"2.5\""}},
      {"--fps 1e400", {"render", dlr, "--fps", "1e400", "--out", png}, {"--fps: got \"1e400\""}},
      {"--step 0x1p-10", {"simulate", dlr, "--step", "0x1p-10"}, {"--step: got \"0x1p-10\""}},
      {"hex in --pose", {"ik", dlr, "--pose", "0x0 0 2 0 0 0"}, {"--pose: '0x0' is not a finite decimal number"}},
      {"hex float in --actuators",
       {"fk", dlr, "--actuators", "0x1p1 2 2 2 2 2"},
       {"--actuators: '0x1p1' is not a finite decimal number"}},
      {"nan in --guess",
       {"fk", dlr, "--actuators", "2 2 2 2 2 2", "--guess", "0 0 nan 0 0 0"},
       {"--guess: 'nan' is not a finite decimal number"}},
      {"--size with a sign", {"render", dlr, "--size", "+640x480", "--out", png}, {"--size: got \"+640x480\""}},
  });
  EXPECT_FALSE(fs::exists(png));
}

TEST(CliInputs, WholeNumbersArePlainDigits) {
  const std::string home = "1.9686 1.9686 1.9686 1.9686 1.9686 1.9686";
  expectRefused({
      {"octal", {"fk", dlr, "--actuators", home, "--all", "--seeds", "010"}, {"--seeds: got \"010\""}},
      {"exponent", {"fk", dlr, "--actuators", home, "--all", "--seeds", "2e2"}, {"--seeds: got \"2e2\""}},
      {"overflow", {"fk", dlr, "--actuators", home, "--all", "--seeds", "99999999999999999999"}, {"--seeds: got"}},
  });
  const CliResult r = runCli({"fk", dlr, "--actuators", home, "--all", "--seeds", "200"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(CliInputs, Issue14Case09_FkOfImpossibleActuatorValuesIsNotConverged) {
  const CliResult r = runCli({"fk", dlr, "--actuators", "1e300 1e300 2 2 2 2"});
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  const json out = parseOut(r);
  EXPECT_FALSE(out["converged"].get<bool>()) << r.out;
  EXPECT_NE(out["status"], "converged");
  // The residual is reported as it is: huge (or null when not finite), never 0.
  EXPECT_TRUE(out["residual_m"].is_null() || out["residual_m"].get<double>() > 1.0) << r.out;
}

}  // namespace
