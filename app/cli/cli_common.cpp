#include "app/cli/cli_common.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "app/render/chart_renderer.hpp"
#include "engine/core/error.hpp"
#include "engine/core/resource_limits.hpp"
#include "engine/core/text_number.hpp"

namespace stewart::cli {
namespace {

double secondsNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Progress appears only after this long, so quick jobs print nothing.
constexpr double kProgressDelaySeconds = 0.5;

std::string unitSuffix(const std::string& unit) {
  return unit.empty() ? "" : " (" + unit + ")";
}

// A CLI11 check over the option's text: `check` returns the refusal's
// "expected ..." part, or "" to accept.
CLI::Validator textCheck(std::function<std::string(const std::string&)> check, std::string description) {
  return CLI::Validator(
      [check = std::move(check)](std::string& text) {
        const std::string expected = check(text);
        return expected.empty() ? std::string() : fmt::format("got \"{}\", expected {}", text, expected);
      },
      std::move(description));
}

CLI::Validator realRange(double lower, double upper, bool lower_open, const std::string& unit) {
  const std::string expected =
      fmt::format("a decimal number in {}{:g}, {:g}]{}", lower_open ? "(" : "[", lower, upper, unitSuffix(unit));
  return textCheck(
      [=](const std::string& text) {
        const std::optional<double> value = parseFiniteNumber(text);
        const bool above = value && (lower_open ? *value > lower : *value >= lower);
        return above && *value <= upper ? std::string() : expected;
      },
      fmt::format("{}{:g}..{:g}", lower_open ? ">" : "", lower, upper));
}

}  // namespace

CLI::Validator realIn(double lower, double upper, const std::string& unit) {
  return realRange(lower, upper, false, unit);
}

CLI::Validator realAbove(double lower_open, double upper, const std::string& unit) {
  return realRange(lower_open, upper, true, unit);
}

CLI::Validator wholeIn(long long lower, long long upper, const std::string& unit) {
  const std::string expected =
      fmt::format("a whole number in [{}, {}]{} in plain digits", lower, upper, unitSuffix(unit));
  return textCheck(
      [=](const std::string& text) {
        // Plain digits only: CLI11 itself would read "010" as octal 8 and "0x10" as 16.
        std::string_view digits(text);
        if (!digits.empty() && digits.front() == '-') digits.remove_prefix(1);
        const bool plain = !digits.empty() && digits.find_first_not_of("0123456789") == std::string_view::npos &&
                           (digits.size() == 1 || digits.front() != '0');
        long long value = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
        const bool whole = plain && ec == std::errc() && end == text.data() + text.size();
        return whole && value >= lower && value <= upper ? std::string() : expected;
      },
      fmt::format("{}..{}", lower, upper));
}

std::pair<int, int> parseFrameSize(const std::string& text, const std::string& option, int msaa) {
  const auto side = [](std::string_view digits) -> std::optional<int> {
    int value = 0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (digits.empty() || digits.front() == '-' || ec != std::errc() || end != digits.data() + digits.size())
      return std::nullopt;
    return value;
  };
  const std::string_view view(text);
  const auto x = view.find('x');
  const auto width = x == std::string_view::npos ? std::nullopt : side(view.substr(0, x));
  const auto height = x == std::string_view::npos ? std::nullopt : side(view.substr(x + 1));
  const auto inRange = [](int pixels) { return pixels >= kMinFrameSide && pixels <= kMaxFrameSide; };
  if (!width || !height || !inRange(*width) || !inRange(*height))
    throw InputError(
        fmt::format("{}: got \"{}\", expected WIDTHxHEIGHT in pixels (plain digits, each in {}..{}), e.g. 1280x720",
                    option, text, kMinFrameSide, kMaxFrameSide));
  requireFrameSize(*width, *height, msaa, option + " " + text);
  return {*width, *height};
}

void drawJobFigures(JobOutcome& outcome, const std::filesystem::path& out_dir) {
  for (const Figure& figure : outcome.figures) {
    try {
      render::writeChartPng(figure.chart, out_dir / figure.file);
      outcome.files.push_back(figure.file);
    } catch (const std::exception& e) {
      outcome.status = "failed";
      if (!outcome.message.empty()) outcome.message += "; ";
      outcome.message += "figure " + figure.file + ": " + e.what();
      return;
    }
  }
}

JobOutcome runRecordedJob(const Project& project, const JobSpec& job, const std::filesystem::path& out_dir,
                          RunRecorder& recorder, ProgressLine& line) {
  try {
    return runJob(project, job, out_dir, [&line](const std::string&, double f) { line.update(f); });
  } catch (const InputError& e) {
    line.finish();
    JobOutcome outcome;
    outcome.name = job.name;
    outcome.kind = job.kind;
    outcome.status = "failed";
    outcome.message = std::string("bad input: ") + e.what();
    recorder.jobFinished(outcome);
    recorder.finish();
    throw;
  }
}

void addOverrideOption(CLI::App& app, std::vector<std::string>& overrides) {
  app.add_option("--set", overrides,
                 "Override a project value for this run only: PATH=VALUE, PATH a JSON pointer (/a/b/0) or dotted "
                 "path (a.b.0), VALUE JSON or text; repeatable. The project file is never modified.")
      ->type_name("PATH=VALUE")
      ->take_all()
      ->allow_extra_args(false);
}

Project loadProjectChecked(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(fmt::format("{}: project file not found", path.string()));
  if (std::filesystem::is_directory(path, ec))
    throw InputError(fmt::format("{}: is a directory, expected a project file (.json)", path.string()));
  return loadProject(path, overrides);
}

std::vector<double> parseNumbers(const std::string& text, const std::string& option, std::size_t expected,
                                 const std::string& meaning) {
  std::string spaced = text;
  for (char& c : spaced)
    if (c == ',' || c == '\t') c = ' ';
  std::vector<double> values;
  std::size_t pos = 0;
  while (pos < spaced.size()) {
    const std::size_t start = spaced.find_first_not_of(' ', pos);
    if (start == std::string::npos) break;
    const std::size_t end = std::min(spaced.find(' ', start), spaced.size());
    const std::string token = spaced.substr(start, end - start);
    const std::optional<double> value = parseFiniteNumber(token);
    if (!value)
      throw InputError(fmt::format("{}: '{}' is not a finite decimal number (in \"{}\"); expected {} numbers: {}",
                                   option, token, text, expected, meaning));
    values.push_back(*value);
    pos = end;
  }
  if (values.size() != expected)
    throw InputError(fmt::format("{}: got {} number{} in \"{}\", expected {}: {}", option, values.size(),
                                 values.size() == 1 ? "" : "s", text, expected, meaning));
  return values;
}

std::vector<double> parseAxisAngles(const Model& model, const std::string& text, bool degrees) {
  const std::size_t count = model.serial_axes.size();
  if (text.empty()) return std::vector<double>(count, 0.0);
  if (count == 0)
    throw InputError(
        fmt::format("--axes: the {} platform '{}' has no serial axes", familyName(model.family), model.name));
  std::string names;
  for (std::size_t k = 0; k < count; ++k) names += fmt::format("{}q{}", k ? " " : "", model.legCount() + k + 1);
  std::vector<double> angles = parseNumbers(text, "--axes", count, names + (degrees ? " [deg]" : " [rad]"));
  if (degrees)
    for (double& a : angles) a = degToRad(a);
  return angles;
}

namespace {

bool isFlatArray(const nlohmann::json& j) {
  if (!j.is_array()) return false;
  for (const auto& e : j)
    if (e.is_structured()) return false;
  return true;
}

// Like dump(2), but arrays of scalars stay on one line (vectors, matrix rows),
// which keeps describe's output readable.
void appendPretty(const nlohmann::json& j, int indent, std::string& out) {
  const std::string pad(indent + 2, ' ');
  if (j.is_object() && !j.empty()) {
    out += "{\n";
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
      out += first ? "" : ",\n";
      first = false;
      out += pad + nlohmann::json(it.key()).dump() + ": ";
      appendPretty(it.value(), indent + 2, out);
    }
    out += "\n" + std::string(indent, ' ') + "}";
  } else if (j.is_array() && !j.empty() && !isFlatArray(j)) {
    out += "[\n";
    for (std::size_t k = 0; k < j.size(); ++k) {
      out += (k ? ",\n" : "") + pad;
      appendPretty(j[k], indent + 2, out);
    }
    out += "\n" + std::string(indent, ' ') + "]";
  } else if (j.is_array()) {
    out += "[";
    for (std::size_t k = 0; k < j.size(); ++k) out += (k ? ", " : "") + j[k].dump();
    out += "]";
  } else {
    out += j.dump();
  }
}

}  // namespace

std::string prettyJson(const nlohmann::json& document) {
  std::string text;
  appendPretty(document, 0, text);
  return text;
}

void printJson(const nlohmann::json& document) {
  const std::string text = prettyJson(document);
  std::fwrite(text.data(), 1, text.size(), stdout);
  std::fputc('\n', stdout);
  std::fflush(stdout);
}

double degToRad(double degrees) {
  return degrees * std::numbers::pi / 180.0;
}

ProgressLine::ProgressLine(std::string label)
    : label_(std::move(label)), tty_(isatty(STDERR_FILENO) == 1), started_(secondsNow()) {}

void ProgressLine::update(double fraction) {
  if (!tty_ || secondsNow() - started_ < kProgressDelaySeconds) return;
  const int percent = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * 100.0);
  if (percent == last_percent_) return;
  last_percent_ = percent;
  shown_ = true;
  std::fprintf(stderr, "\r%s %3d%%", label_.c_str(), percent);
  std::fflush(stderr);
}

void ProgressLine::finish() {
  if (!shown_) return;
  // Clear the progress line so the next message starts on a clean line.
  std::fprintf(stderr, "\r%*s\r", static_cast<int>(label_.size()) + 6, "");
  std::fflush(stderr);
  shown_ = false;
}

}  // namespace stewart::cli
