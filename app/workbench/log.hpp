#pragma once
// Every message, warning and error since the application started, in order.
// Thread-safe: background jobs log from their own threads.

#include <chrono>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

namespace stewart::workbench {

enum class LogLevel { Info, Warning, Error };
const char* logLevelName(LogLevel level);  // "info", "warning", "error"

struct LogEntry {
  double seconds = 0.0;  // since the log was created (or by the clock given to setClock)
  LogLevel level = LogLevel::Info;
  std::string text;
};

class Log {
 public:
  Log();
  // Where entry times come from from now on: seconds the clock returns
  // (called from any thread). A scripted GUI run uses its script time, so
  // what the Log panel shows does not depend on the machine's speed. An
  // empty function restores the wall clock since the log was created.
  void setClock(std::function<double()> seconds);
  void add(LogLevel level, std::string text);
  void info(std::string text) { add(LogLevel::Info, std::move(text)); }
  void warning(std::string text) { add(LogLevel::Warning, std::move(text)); }
  void error(std::string text) { add(LogLevel::Error, std::move(text)); }
  // A copy of the entries (the panel draws it; the log keeps growing meanwhile).
  std::vector<LogEntry> entries() const;
  std::size_t size() const;
  int count(LogLevel level) const;
  // True if some entry contains `text` (script assertions).
  bool contains(const std::string& text) const;

 private:
  mutable std::mutex mutex_;
  std::chrono::steady_clock::time_point start_;
  std::function<double()> clock_;
  std::vector<LogEntry> entries_;
};

}  // namespace stewart::workbench
