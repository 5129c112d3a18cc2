#pragma once
// PID tuning panel: the gains of every actuator (from the project's tune or
// simulate job, else defaultGains), the step response of one actuator
// computed in the background by the engine's closed-chain simulation
// (engine/tuning/tuning.hpp) with its rise time, overshoot and settling
// time, the closed-loop bandwidth from sine dwells, relay auto-tuning (Ziegler-Nichols) that fills suggested gains, and
// up to four named gain sets whose step responses are overlaid and tabulated.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/tuning/tuning.hpp"
#include "panels/plot_widget.hpp"

namespace stewart {
struct Project;
}

namespace stewart::workbench {
struct AppState;
}

namespace stewart::panels {

// A step response with what it was computed from.
struct TunedStep {
  int actuator = 0;
  long revision = 0;            // document revision
  std::vector<PidGains> gains;  // every actuator's gains during the run
  StepResponse response;
};

// A named gain set kept for comparison.
struct GainSetEntry {
  std::string name;
  std::vector<PidGains> gains;    // every actuator
  std::optional<TunedStep> step;  // null while its step response is computed
};

// What background jobs write (through a shared_ptr their finish lambdas
// capture; the panel state outlives every job).
struct TuningData {
  std::string source_key;       // project the gains were initialised for (path, family, legs)
  std::string gains_source;     // "tune job 'x'", "simulate job 'y'", "defaultGains"
  std::vector<PidGains> gains;  // edited gains, one per actuator
  std::optional<TunedStep> step;
  struct Relay {
    int actuator = 0;
    long revision = 0;
    RelayTuning result;
    PidGains previous;     // the actuator's gains before the suggestion was filled in
    RelayOptions options;  // as run (the retry's, if there was one)
    std::string note;      // "retried with ..." when the first relay did not converge
  };
  std::optional<Relay> relay;
  struct Bandwidth {
    int actuator = 0;
    long revision = 0;
    std::vector<PidGains> gains;
    FrequencyResponse result;
  };
  std::optional<Bandwidth> frequency;  // closed-loop frequency response of the selected actuator
  std::vector<GainSetEntry> sets;      // at most kMaxGainSets
};

inline constexpr int kMaxGainSets = 4;

struct TuningPanelState {
  std::shared_ptr<TuningData> data = std::make_shared<TuningData>();
  int actuator = 0;        // 0-based
  double amplitude = 0.0;  // m or rad; 0 = 2 % of the range
  double duration_s = 1.0;
  double relay_amplitude = 0.0;  // N or N m; 0 = 10 % of the force limit (retried at 50 % if it does not converge)
  double hysteresis = 0.0;       // m or rad; 0 = 0.5 % of the actuator's range
  double relay_duration_s = 4.0;
  std::string set_name;  // name for "Keep as set"; empty = "set N"
  PlotView step_view, effort_view, compare_view;
};

void drawTuningPanel(workbench::AppState& state, TuningPanelState& panel);

// --- helpers without ImGui (tested directly) ---

// The gains the panel starts from: the first tune job's starting gains, else
// the first simulate job's gains, else defaultGains(model); always one per
// actuator. `source` names where they came from; `actuator` is set to the tune job's actuator (else 0).
std::vector<PidGains> initialGains(const Project& project, std::string* source = nullptr, int* actuator = nullptr);
// Expands a gain list ("one per actuator, or one for all", empty = defaults) to one per actuator.
std::vector<PidGains> gainsPerActuator(const Model& model, const std::vector<PidGains>& gains);
// The units of kp, ki, kd for the model's actuators: {"N/m", "N/(m s)", "N s/m"} or the N m/rad forms.
std::vector<std::string> gainUnits(const Model& model);
// True when two gain lists are equal (kp, ki, kd, cutoff, back-calculation).
bool sameGains(const std::vector<PidGains>& a, const std::vector<PidGains>& b);
// The name "Keep as set" gives: `wanted` if non-empty and unused, else "set N" with the first free N
// (a used wanted name gets " 2", " 3", ...).
std::string uniqueSetName(const std::vector<GainSetEntry>& sets, const std::string& wanted);
// Relay options for the panel's settings: amplitude 0 and hysteresis 0 stay 0, for autoTune
// (engine/tuning/tuning.hpp) to fill in as it does for the tune job.
RelayOptions relayOptionsFor(const Model& model, int actuator, double amplitude = 0.0, double hysteresis = 0.0,
                             double duration_s = 4.0);
}  // namespace stewart::panels
