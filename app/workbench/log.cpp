#include "app/workbench/log.hpp"

#include <algorithm>
#include <cstdio>

namespace stewart::workbench {

const char* logLevelName(LogLevel level) {
  switch (level) {
    case LogLevel::Info:
      return "info";
    case LogLevel::Warning:
      return "warning";
    case LogLevel::Error:
      return "error";
  }
  return "?";
}

Log::Log() : start_(std::chrono::steady_clock::now()) {}

void Log::setClock(std::function<double()> seconds) {
  std::lock_guard lock(mutex_);
  clock_ = std::move(seconds);
}

void Log::add(LogLevel level, std::string text) {
  // Warnings and errors also go to stderr, so a headless run shows them.
  if (level != LogLevel::Info) std::fprintf(stderr, "stewart gui: %s: %s\n", logLevelName(level), text.c_str());
  std::lock_guard lock(mutex_);
  const double seconds =
      clock_ ? clock_() : std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  entries_.push_back({seconds, level, std::move(text)});
}

std::vector<LogEntry> Log::entries() const {
  std::lock_guard lock(mutex_);
  return entries_;
}

std::size_t Log::size() const {
  std::lock_guard lock(mutex_);
  return entries_.size();
}

int Log::count(LogLevel level) const {
  std::lock_guard lock(mutex_);
  return static_cast<int>(
      std::count_if(entries_.begin(), entries_.end(), [&](const LogEntry& e) { return e.level == level; }));
}

bool Log::contains(const std::string& text) const {
  std::lock_guard lock(mutex_);
  return std::any_of(entries_.begin(), entries_.end(),
                     [&](const LogEntry& e) { return e.text.find(text) != std::string::npos; });
}

}  // namespace stewart::workbench
