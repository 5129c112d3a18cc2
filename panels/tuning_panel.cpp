#include "panels/tuning_panel.hpp"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <variant>

#include "app/workbench/app_state.hpp"
#include "engine/project/project.hpp"
#include "panels/widgets.hpp"

namespace stewart::panels {

std::vector<PidGains> gainsPerActuator(const Model& model, const std::vector<PidGains>& gains) {
  const int n = model.legCount();
  if (gains.empty()) return defaultGains(model);
  if (static_cast<int>(gains.size()) == n) return gains;
  return std::vector<PidGains>(n, gains.front());
}

std::vector<PidGains> initialGains(const Project& project, std::string* source, int* actuator) {
  if (actuator) *actuator = 0;
  for (const JobSpec& job : project.jobs)
    if (const auto* tune = std::get_if<TuneJobSpec>(&job.spec); tune && !tune->options.control.gains.empty()) {
      if (source) *source = "tune job '" + job.name + "'";
      if (actuator) *actuator = tune->actuator;
      return gainsPerActuator(project.model, tune->options.control.gains);
    }
  for (const JobSpec& job : project.jobs)
    if (const auto* sim = std::get_if<SimulateJobSpec>(&job.spec); sim && !sim->options.control.gains.empty()) {
      if (source) *source = "simulate job '" + job.name + "'";
      return gainsPerActuator(project.model, sim->options.control.gains);
    }
  if (source) *source = "defaultGains (no job sets gains)";
  return defaultGains(project.model);
}

std::vector<std::string> gainUnits(const Model& model) {
  if (model.isRotary()) return {"N m/rad", "N m/(rad s)", "N m s/rad"};
  return {"N/m", "N/(m s)", "N s/m"};
}

bool sameGains(const std::vector<PidGains>& a, const std::vector<PidGains>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].kp != b[i].kp || a[i].ki != b[i].ki || a[i].kd != b[i].kd ||
        a[i].derivative_cutoff_hz != b[i].derivative_cutoff_hz ||
        a[i].back_calculation_gain != b[i].back_calculation_gain)
      return false;
  return true;
}

std::string uniqueSetName(const std::vector<GainSetEntry>& sets, const std::string& wanted) {
  const auto used = [&](const std::string& name) {
    return std::any_of(sets.begin(), sets.end(), [&](const GainSetEntry& s) { return s.name == name; });
  };
  if (!wanted.empty()) {
    if (!used(wanted)) return wanted;
    for (int k = 2;; ++k)
      if (!used(wanted + " " + std::to_string(k))) return wanted + " " + std::to_string(k);
  }
  for (int k = 1;; ++k)
    if (!used("set " + std::to_string(k))) return "set " + std::to_string(k);
}

RelayOptions relayOptionsFor(const Model& model, int actuator, double amplitude, double hysteresis, double duration_s) {
  RelayOptions relay;
  relay.actuator = actuator;
  relay.relay_amplitude = amplitude;
  relay.duration_s = duration_s;
  (void)model;
  relay.hysteresis = hysteresis;  // 0: autoTune's default, 0.5 % of the range
  return relay;
}

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// Display scale of actuator positions: mm or deg, as the tune job's figures.
double positionScale(const Model& model) {
  return model.isRotary() ? kRadToDeg : 1000.0;
}
const char* positionUnit(const Model& model) {
  return model.isRotary() ? "deg" : "mm";
}
const char* effortUnit(const Model& model) {
  return model.isRotary() ? "N m" : "N";
}

std::string sourceKey(const workbench::AppState& state, const Project& project) {
  return state.document.path().string() + "|" + familyName(project.model.family) + "|" +
         std::to_string(project.model.legCount());
}

void textOrDash(const char* format, double v) {
  if (std::isfinite(v))
    ImGui::Text(format, v);
  else
    ImGui::TextDisabled("-");
}

// Rise time, overshoot, settling, steady-state error and peak effort in one line.
void stepReadouts(const Model& model, const StepResponse& r) {
  const double scale = positionScale(model);
  ImGui::Text("step %.4g %s:", r.amplitude * scale, positionUnit(model));
  ImGui::SameLine();
  if (std::isfinite(r.rise_time_s))
    ImGui::Text("rise %.4g s", r.rise_time_s);
  else
    ImGui::TextColored(toVec4(kWarningColour), "never reaches 90 %%");
  ImGui::SameLine();
  ImGui::TextColored(toVec4(r.overshoot > 0.2 ? kWarningColour : kOkColour), "overshoot %.1f %%", 100.0 * r.overshoot);
  ImGui::SameLine();
  if (std::isfinite(r.settling_time_s))
    ImGui::Text("settling (2 %%) %.4g s", r.settling_time_s);
  else
    ImGui::TextColored(toVec4(kWarningColour), "does not settle");
  ImGui::Text("steady-state error %.3g %s, peak effort %.4g %s", r.steady_state_error * scale, positionUnit(model),
              r.peak_effort, effortUnit(model));
  if (r.status != SimulationStatus::Completed)
    ImGui::TextColored(toVec4(kErrorColour), "%s: %s", simulationStatusName(r.status), r.message.c_str());
}

// Scaled copies of a response for plotting (spans need storage that outlives the plot call).
std::vector<double> scaled(const std::vector<double>& v, double scale) {
  std::vector<double> out(v.size());
  std::transform(v.begin(), v.end(), out.begin(), [scale](double x) { return x * scale; });
  return out;
}

// Starts a step response job; `set_name` empty: the panel's current step, else the step of that kept set.
void startStep(workbench::AppState& state, const std::shared_ptr<const Project>& project,
               const std::shared_ptr<TuningData>& data, const std::vector<PidGains>& gains,
               const StepResponseOptions& options, const std::string& set_name) {
  const long revision = state.document.compiledRevision();
  const std::string job = set_name.empty() ? "tuning step response actuator " + std::to_string(options.actuator + 1)
                                           : "tuning step response " + set_name;
  state.jobs.start(
      job, [project, data, gains, options, set_name, revision](workbench::JobControl& control) -> workbench::JobFinish {
        control.setStatus("simulating");
        // stepResponse has no progress or cancel hook: the run is short (about a second of simulated time).
        TunedStep step{options.actuator, revision, gains, stepResponse(project->model, gains, options)};
        control.setProgress(1.0);
        return [data, set_name, step = std::move(step)](workbench::AppState& s) {
          if (step.response.status != SimulationStatus::Completed)
            s.log.warning("step response: " + std::string(simulationStatusName(step.response.status)) + ": " +
                          step.response.message);
          if (set_name.empty()) {
            data->step = step;
            return;
          }
          for (GainSetEntry& set : data->sets)
            if (set.name == set_name) set.step = step;
        };
      });
}

// A number field tracked as `name` (its frame only, so a scripted click lands in it) with `text` after it.
bool doubleField(const char* name, const char* text, double* value, float width) {
  ImGui::SetNextItemWidth(width);
  const bool changed = ImGui::InputDouble((std::string("##") + name).c_str(), value, 0.0, 0.0, "%.4g");
  trackItem(name);
  ImGui::SameLine(0, 4);
  ImGui::TextUnformatted(text);
  return changed;
}

void drawGainTable(TuningPanelState& panel, const Model& model) {
  TuningData& data = *panel.data;
  const std::vector<std::string> units = gainUnits(model);
  ImGui::Text("Gains per actuator (from %s)", data.gains_source.c_str());
  helpMarker(
      "u = Kp e + Ki integral(e) + Kd de/dt on the actuator's position error; the rows apply to every "
      "experiment below (the other actuators hold home under their own gains).");
  const ImGuiTableFlags flags = ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchSame;
  if (!ImGui::BeginTable("gains", 4, flags)) return;
  ImGui::TableSetupColumn("actuator", ImGuiTableColumnFlags_WidthFixed, 70.0f);
  ImGui::TableSetupColumn(("kp [" + units[0] + "]").c_str());
  ImGui::TableSetupColumn(("ki [" + units[1] + "]").c_str());
  ImGui::TableSetupColumn(("kd [" + units[2] + "]").c_str());
  ImGui::TableHeadersRow();
  for (int i = 0; i < static_cast<int>(data.gains.size()); ++i) {
    PidGains& g = data.gains[i];
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    if (ImGui::Selectable((std::to_string(i + 1) + "##actuator row").c_str(), panel.actuator == i, 0))
      panel.actuator = i;
    trackItem("actuator" + std::to_string(i + 1));
    const char* names[] = {"kp", "ki", "kd"};
    double* values[] = {&g.kp, &g.ki, &g.kd};
    for (int c = 0; c < 3; ++c) {
      ImGui::TableNextColumn();
      ImGui::SetNextItemWidth(-1);
      const std::string label = "##" + std::string(names[c]) + " " + std::to_string(i + 1);
      ImGui::InputDouble(label.c_str(), values[c], 0.0, 0.0, "%.6g");
      trackItem(std::string(names[c]) + std::to_string(i + 1));
      *values[c] = std::max(0.0, *values[c]);
    }
  }
  ImGui::EndTable();
}

// Writes the table's gains into every simulate job's control.gains (one document edit, undoable).
void queueWriteGains(workbench::AppState& state, const std::vector<PidGains>& gains) {
  nlohmann::json list = nlohmann::json::array();
  for (const PidGains& g : gains) {
    nlohmann::json entry = {{"kp", g.kp}, {"ki", g.ki}, {"kd", g.kd}};
    if (g.derivative_cutoff_hz > 0.0) entry["derivative_cutoff"] = g.derivative_cutoff_hz;
    if (g.back_calculation_gain != 1.0) entry["back_calculation"] = g.back_calculation_gain;
    list.push_back(std::move(entry));
  }
  state.queue("write gains", [list](workbench::AppState& s) {
    int written = 0;
    s.document.edit("write tuned gains to the simulate jobs", [&](nlohmann::json& d) {
      if (!d.contains("jobs") || !d["jobs"].is_array()) return;
      for (auto& job : d["jobs"])
        if (job.value("kind", std::string()) == "simulate") {
          job["control"]["gains"] = list;
          ++written;
        }
    });
    if (written == 0)
      s.log.warning("write gains: the project has no simulate job");
    else
      s.log.info("wrote the tuned gains to " + std::to_string(written) + " simulate job(s)");
  });
}

// "Keep as set" with its name field: the table's gains kept under a name, with a step response of the
// selected actuator (the current one if it is of these gains, else one computed in the background).
void drawKeepAsSet(workbench::AppState& state, TuningPanelState& panel, const std::shared_ptr<const Project>& project) {
  TuningData& data = *panel.data;
  const bool full = static_cast<int>(data.sets.size()) >= kMaxGainSets;
  ImGui::SetNextItemWidth(110);
  ImGui::InputText("##set name", &panel.set_name);
  trackItem("set_name");
  ImGui::SameLine(0, 4);
  ImGui::TextUnformatted("set name");
  ImGui::SameLine();
  ImGui::BeginDisabled(full);
  if (button("Keep as set")) {
    GainSetEntry entry{uniqueSetName(data.sets, panel.set_name), data.gains, std::nullopt};
    // Reuse the current step response when it is of these gains, this actuator and this project version.
    if (data.step && sameGains(data.step->gains, data.gains) && data.step->actuator == panel.actuator &&
        data.step->revision == state.document.compiledRevision())
      entry.step = data.step;
    const bool needs_step = !entry.step;
    data.sets.push_back(entry);
    panel.set_name.clear();
    if (needs_step) {
      StepResponseOptions options;
      options.actuator = panel.actuator;
      options.amplitude = panel.amplitude;
      options.duration_s = panel.duration_s;
      startStep(state, project, panel.data, entry.gains, options, entry.name);
    }
  }
  ImGui::EndDisabled();
  helpMarker(
      "Keeps the table's gains under a name (at most 4) with the step response of the selected actuator; "
      "their responses are overlaid below.");
  ImGui::SameLine();
  if (full)
    ImGui::TextDisabled("(4/4: remove one)");
  else
    ImGui::TextDisabled("(%d/4)", static_cast<int>(data.sets.size()));
}

void drawStepSection(workbench::AppState& state, TuningPanelState& panel,
                     const std::shared_ptr<const Project>& project) {
  TuningData& data = *panel.data;
  const Model& model = project->model;
  const double scale = positionScale(model);
  const std::string which = std::to_string(panel.actuator + 1);
  const bool step_running = state.jobs.isRunning("tuning step response actuator " + which);
  const bool relay_running = state.jobs.isRunning("tuning auto-tune actuator " + which);

  double amplitude_display = panel.amplitude * scale;
  if (doubleField("step", model.isRotary() ? "step [deg]" : "step [mm]", &amplitude_display, 90))
    panel.amplitude = std::max(0.0, amplitude_display / scale);
  helpMarker("0 = 2 % of the actuator's range.");
  ImGui::SameLine();
  doubleField("duration", "duration [s]", &panel.duration_s, 70);
  panel.duration_s = std::clamp(panel.duration_s, 0.05, 20.0);
  ImGui::SameLine(0, 16);
  // The buttons wrap to the next line when the panel is narrow (they must stay clickable).
  if (ImGui::GetContentRegionAvail().x < 230) ImGui::NewLine();
  ImGui::BeginDisabled(step_running);
  if (button("Step response")) {
    StepResponseOptions options;
    options.actuator = panel.actuator;
    options.amplitude = panel.amplitude;
    options.duration_s = panel.duration_s;
    startStep(state, project, panel.data, data.gains, options, {});
  }
  ImGui::EndDisabled();
  ImGui::SameLine();
  const bool bandwidth_running = state.jobs.isRunning("tuning bandwidth actuator " + which);
  ImGui::BeginDisabled(bandwidth_running);
  if (button("Bandwidth")) {
    const int actuator = panel.actuator;
    const long revision = state.document.compiledRevision();
    const std::vector<PidGains> gains = data.gains;
    auto shared = panel.data;
    state.jobs.start(
        "tuning bandwidth actuator " + which,
        [project, shared, gains, actuator, revision](workbench::JobControl& control) -> workbench::JobFinish {
          control.setStatus("sine dwells 0.2..20 Hz");
          FrequencyResponseOptions options;
          options.actuator = actuator;
          // frequencyResponse has no progress or cancel hook; 12 dwells are a few seconds of computing.
          FrequencyResponse result = frequencyResponse(project->model, gains, options);
          control.setProgress(1.0);
          return [shared, actuator, revision, gains, result = std::move(result)](workbench::AppState& s) {
            if (result.status != SimulationStatus::Completed)
              s.log.warning("frequency response: " + std::string(simulationStatusName(result.status)) + ": " +
                            result.message);
            shared->frequency = TuningData::Bandwidth{actuator, revision, gains, result};
          };
        });
  }
  ImGui::EndDisabled();
  helpMarker(
      "Closed-loop frequency response of the selected actuator by sine dwells at 12 frequencies from 0.2 "
      "to 20 Hz; the bandwidth is where the gain first falls below -3 dB.");
  doubleField("relay", model.isRotary() ? "relay [N m]" : "relay [N]", &panel.relay_amplitude, 80);
  panel.relay_amplitude = std::max(0.0, panel.relay_amplitude);
  helpMarker(
      "Auto-tune's relay effort about the static load; 0 = 10 % of the force limit, and 50 % if that "
      "finds no steady oscillation.");
  ImGui::SameLine(0, 16);
  double hysteresis_display = panel.hysteresis * scale;
  if (doubleField("hysteresis", model.isRotary() ? "hyst. [deg]" : "hyst. [mm]", &hysteresis_display, 60))
    panel.hysteresis = std::max(0.0, hysteresis_display / scale);
  helpMarker("Relay hysteresis; 0 = 0.5 % of the actuator's range.");
  ImGui::SameLine(0, 16);
  if (ImGui::GetContentRegionAvail().x < 100) ImGui::NewLine();
  ImGui::BeginDisabled(relay_running);
  if (button("Auto-tune")) {
    const int actuator = panel.actuator;
    const long revision = state.document.compiledRevision();
    const std::vector<PidGains> hold = data.gains;
    const RelayOptions options =
        relayOptionsFor(model, actuator, panel.relay_amplitude, panel.hysteresis, panel.relay_duration_s);
    auto shared = panel.data;
    state.jobs.start(
        "tuning auto-tune actuator " + which,
        [project, shared, hold, actuator, revision, options](workbench::JobControl& control) -> workbench::JobFinish {
          control.setStatus("relay feedback");
          const AutoTuning tuning = autoTune(project->model, hold, options);
          const RelayTuning& r = tuning.result;
          const RelayOptions& used = tuning.used;
          const std::string& note = tuning.note;
          control.setProgress(1.0);
          return [shared, r, actuator, revision, used, note](workbench::AppState& s) {
            TuningData::Relay relay{actuator, revision, r, {}, used, note};
            if (actuator < static_cast<int>(shared->gains.size())) {
              relay.previous = shared->gains[actuator];
              if (r.converged) {
                // Keep the filter and anti-windup settings; the relay suggests kp, ki, kd.
                shared->gains[actuator].kp = r.gains.kp;
                shared->gains[actuator].ki = r.gains.ki;
                shared->gains[actuator].kd = r.gains.kd;
              }
            }
            if (r.converged)
              s.log.info("auto-tune actuator " + std::to_string(actuator + 1) + ": Ziegler-Nichols gains filled in");
            else
              s.log.warning("auto-tune actuator " + std::to_string(actuator + 1) + ": " + r.message);
            shared->relay = std::move(relay);
          };
        });
  }
  ImGui::EndDisabled();
  helpMarker(
      "Relay feedback (Astrom-Hagglund) on the selected actuator, hysteresis 0.5 % of its range; the "
      "ultimate gain and period give Ziegler-Nichols gains (Kp 0.6 Ku, Ti Tu/2, Td Tu/8), filled into its "
      "row.");
  if (button("Apply to all actuators")) {
    const PidGains g = data.gains[panel.actuator];
    std::fill(data.gains.begin(), data.gains.end(), g);
  }
  ImGui::SameLine();
  if (button("Reset gains")) {
    data.gains = initialGains(*project, &data.gains_source);
  }
  ImGui::SameLine();
  if (button("Write to simulate jobs")) queueWriteGains(state, data.gains);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "Stores these gains in every simulate job of the project (control.gains), as one undoable edit;\n"
        "the Simulation panel and `stewart run` then use them.");
  ImGui::SameLine(0, 16);
  if (ImGui::GetContentRegionAvail().x < 330) ImGui::NewLine();
  drawKeepAsSet(state, panel, project);

  if (data.relay) {
    const auto& r = data.relay->result;
    const std::vector<std::string> units = gainUnits(model);
    ImGui::PushTextWrapPos(0.0f);
    // Amplitude 0 is the engine's 10 % of the force limit (or of the static load when unlimited).
    const double limit = model.actuator_limits[data.relay->actuator].max_force;
    const double d = data.relay->options.relay_amplitude != 0.0 ? data.relay->options.relay_amplitude : 0.1 * limit;
    if (r.converged) {
      ImGui::Text(
          "Auto-tune actuator %d (relay %.4g %s, hysteresis %.3g %s): Ku %.4g %s, Tu %.4g s, oscillation "
          "%.3g %s",
          data.relay->actuator + 1, d, effortUnit(model), data.relay->options.hysteresis * scale, positionUnit(model),
          r.ultimate_gain, units[0].c_str(), r.ultimate_period_s, r.oscillation_amplitude * scale, positionUnit(model));
      if (!data.relay->note.empty()) ImGui::TextDisabled("%s", data.relay->note.c_str());
      ImGui::Text("suggested kp %.4g, ki %.4g, kd %.4g (was %.4g, %.4g, %.4g)", r.gains.kp, r.gains.ki, r.gains.kd,
                  data.relay->previous.kp, data.relay->previous.ki, data.relay->previous.kd);
      if (button("Undo auto-tune") && data.relay->actuator < static_cast<int>(data.gains.size())) {
        data.gains[data.relay->actuator] = data.relay->previous;
        data.relay.reset();
      }
    } else {
      ImGui::TextColored(toVec4(kWarningColour),
                         "Auto-tune actuator %d found no steady oscillation (try a larger relay effort or "
                         "hysteresis): %s",
                         data.relay->actuator + 1, r.message.c_str());
    }
    ImGui::PopTextWrapPos();
  }

  if (data.frequency) {
    const auto& f = *data.frequency;
    const bool current = sameGains(f.gains, data.gains) && f.revision == state.document.compiledRevision();
    if (std::isfinite(f.result.bandwidth_hz))
      ImGui::Text("Bandwidth of actuator %d (-3 dB): %.3g Hz%s", f.actuator + 1, f.result.bandwidth_hz,
                  current ? "" : " (other gains or project version)");
    else
      ImGui::Text("Bandwidth of actuator %d: above %.3g Hz (gain never below -3 dB)%s", f.actuator + 1,
                  f.result.points.empty() ? 0.0 : f.result.points.back().frequency_hz,
                  current ? "" : " (other gains or project version)");
    if (ImGui::IsItemHovered() && !f.result.points.empty()) {
      ImGui::BeginTooltip();
      for (const FrequencyPoint& p : f.result.points)
        ImGui::Text("%7.3g Hz: %6.2f dB, %7.1f deg", p.frequency_hz, p.gain_db, p.phase_deg);
      ImGui::EndTooltip();
    }
  }

  if (!data.step) {
    ImGui::TextDisabled("Press \"Step response\" to simulate a step of actuator %d from home.", panel.actuator + 1);
    return;
  }
  const TunedStep& step = *data.step;
  if (step.revision != state.document.compiledRevision())
    ImGui::TextColored(toVec4(kWarningColour), "Computed for an earlier version of the project.");
  if (!sameGains(step.gains, data.gains))
    ImGui::TextColored(toVec4(kWarningColour), "Computed with other gains than those in the table.");
  ImGui::Text("Step response of actuator %d:", step.actuator + 1);
  stepReadouts(model, step.response);

  const StepResponse& r = step.response;
  const std::vector<double> y = scaled(r.response, scale);
  const std::vector<double> target(r.time.size(), r.amplitude * scale);
  std::vector<PlotSeries> series{{"response", r.time, y, plotPaletteColour(0), false},
                                 {"command", r.time, target, IM_COL32(150, 150, 150, 255), true}};
  PlotConfig config;
  config.x_label = "time from the step";
  config.y_label = "position from home";
  config.y_unit = positionUnit(model);
  plot("step plot", config, series, panel.step_view, {0, 170});
  PlotSeries effort{"effort", r.time, r.effort, plotPaletteColour(1), false};
  PlotConfig effort_config;
  effort_config.x_label = "time from the step";
  effort_config.y_label = "effort";
  effort_config.y_unit = effortUnit(model);
  effort_config.legend = false;
  const double limit = model.actuator_limits[step.actuator].max_force;
  if (limit > 0.0 && std::isfinite(limit)) {
    effort_config.y_limit_low = -limit;
    effort_config.y_limit_high = limit;
  }
  plot("effort plot", effort_config, std::span<const PlotSeries>(&effort, 1), panel.effort_view, {0, 100});
}

void drawCompareSection(TuningPanelState& panel, const std::shared_ptr<const Project>& project) {
  TuningData& data = *panel.data;
  const Model& model = project->model;
  if (data.sets.empty()) {
    ImGui::TextDisabled("No gain sets kept yet.");
    return;
  }
  const double scale = positionScale(model);
  const std::vector<std::string> units = gainUnits(model);
  const ImGuiTableFlags flags = ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp;
  int remove = -1;
  if (ImGui::BeginTable("gain sets", 9, flags)) {
    ImGui::TableSetupColumn("set");
    ImGui::TableSetupColumn("act.");
    ImGui::TableSetupColumn(("kp [" + units[0] + "]").c_str());
    ImGui::TableSetupColumn("ki");
    ImGui::TableSetupColumn(("kd [" + units[2] + "]").c_str());
    ImGui::TableSetupColumn("rise [s]");
    ImGui::TableSetupColumn("overshoot [%]");
    ImGui::TableSetupColumn("settling [s]");
    ImGui::TableSetupColumn("");
    ImGui::TableHeadersRow();
    for (int k = 0; k < static_cast<int>(data.sets.size()); ++k) {
      const GainSetEntry& set = data.sets[k];
      const int actuator = set.step ? set.step->actuator : panel.actuator;
      const PidGains& g = set.gains[std::min<std::size_t>(actuator, set.gains.size() - 1)];
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextColored(toVec4(plotPaletteColour(k)), "%s", set.name.c_str());
      ImGui::TableNextColumn();
      ImGui::Text("%d", actuator + 1);
      ImGui::TableNextColumn();
      ImGui::Text("%.4g", g.kp);
      ImGui::TableNextColumn();
      ImGui::Text("%.4g", g.ki);
      ImGui::TableNextColumn();
      ImGui::Text("%.4g", g.kd);
      if (set.step) {
        const StepResponse& r = set.step->response;
        ImGui::TableNextColumn();
        textOrDash("%.4g", r.rise_time_s);
        ImGui::TableNextColumn();
        ImGui::Text("%.1f", 100.0 * r.overshoot);
        ImGui::TableNextColumn();
        textOrDash("%.4g", r.settling_time_s);
      } else {
        for (int c = 0; c < 3; ++c) {
          ImGui::TableNextColumn();
          ImGui::TextDisabled("...");
        }
      }
      ImGui::TableNextColumn();
      ImGui::PushID(k);
      if (button(("Load##" + set.name).c_str())) data.gains = set.gains;
      ImGui::SameLine();
      if (button(("Remove##" + set.name).c_str())) remove = k;
      ImGui::PopID();
    }
    ImGui::EndTable();
  }
  if (remove >= 0) data.sets.erase(data.sets.begin() + remove);

  std::vector<std::vector<double>> ys;
  ys.reserve(data.sets.size());
  std::vector<PlotSeries> series;
  for (int k = 0; k < static_cast<int>(data.sets.size()); ++k) {
    const GainSetEntry& set = data.sets[k];
    if (!set.step) continue;
    ys.push_back(scaled(set.step->response.response, scale));
    series.push_back({set.name + " (actuator " + std::to_string(set.step->actuator + 1) + ")", set.step->response.time,
                      ys.back(), plotPaletteColour(k), false});
  }
  if (series.empty()) return;
  PlotConfig config;
  config.x_label = "time from the step";
  config.y_label = "position from home";
  config.y_unit = positionUnit(model);
  plot("compare plot", config, series, panel.compare_view, {0, 260});
}

}  // namespace

void drawTuningPanel(workbench::AppState& state, TuningPanelState& panel) {
  auto project = state.document.project();
  if (!project) {
    ImGui::TextDisabled("No valid project: fix the document to tune its controllers.");
    return;
  }
  const Model& model = project->model;
  const std::string key = sourceKey(state, *project);
  if (panel.data->source_key != key || static_cast<int>(panel.data->gains.size()) != model.legCount()) {
    // Another project (or one with another actuator count): start again from its gains.
    // A new object, so that jobs still running for the old project finish into the old one.
    panel.data = std::make_shared<TuningData>();
    panel.data->source_key = key;
    panel.data->gains = initialGains(*project, &panel.data->gains_source, &panel.actuator);
  }
  panel.actuator = std::clamp(panel.actuator, 0, model.legCount() - 1);

  drawGainTable(panel, model);
  ImGui::Text("Selected actuator: %d (click a row)", panel.actuator + 1);
  if (ImGui::BeginTabBar("tuning views")) {
    if (beginTabItem("Step response")) {
      drawStepSection(state, panel, project);
      ImGui::EndTabItem();
    }
    if (beginTabItem("Compare gain sets")) {
      drawCompareSection(panel, project);
      ImGui::EndTabItem();
    }
    ImGui::EndTabBar();
  }
}

}  // namespace stewart::panels
