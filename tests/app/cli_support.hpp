#pragma once
// Helpers of the CLI tests: run the built `stewart` binary (STEWART_CLI) with
// arguments, capture stdout, stderr and the exit code; scratch folders under
// STEWART_TEST_OUTPUT_DIR/cli/<test>.

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace stewart::test::cli {

namespace fs = std::filesystem;
using nlohmann::json;

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string shellQuote(const std::string& arg) {
  std::string quoted = "'";
  for (char c : arg) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

inline std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline fs::path sourceDir() {
  return fs::path(STEWART_SOURCE_DIR);
}
inline fs::path project(const std::string& name) {
  return sourceDir() / "projects" / name;
}

// A fresh scratch folder named after the running test.
inline fs::path scratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir =
      fs::path(STEWART_TEST_OUTPUT_DIR) / "cli" / (std::string(info->test_suite_name()) + "." + info->name());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The binary under test: STEWART_CLI, or $STEWART_CLI_UNDER_TEST if set (to
// run these tests against another build, e.g. to see a regression test fail
// on the code before its fix).
inline std::string cliBinary() {
  const char* other = std::getenv("STEWART_CLI_UNDER_TEST");
  return other != nullptr && *other != '\0' ? std::string(other) : std::string(STEWART_CLI);
}

// Runs the CLI with arguments through the shell, capturing stdout, stderr and the exit code.
inline CliResult runCli(const std::vector<std::string>& args) {
  static int counter = 0;
  // Strings are appended, not built with "literal" + string: g++ 12 warns falsely (-Wrestrict) on that.
  // ctest runs each test in its own process, in parallel: the pid keeps names apart.
  std::string err_name = "stderr_";
  err_name += std::to_string(getpid());
  err_name += '_';
  err_name += std::to_string(++counter);
  err_name += ".txt";
  const fs::path err_file = fs::path(STEWART_TEST_OUTPUT_DIR) / "cli" / err_name;
  fs::create_directories(err_file.parent_path());
  std::string command = shellQuote(cliBinary());
  for (const std::string& a : args) {
    command += ' ';
    command += shellQuote(a);
  }
  command += " 2>";
  command += shellQuote(err_file.string());
  command += " </dev/null";
  CliResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) result.out.append(buffer, n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.err = readFile(err_file);
  fs::remove(err_file);
  return result;
}

inline json parseOut(const CliResult& r) {
  try {
    return json::parse(r.out);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "stdout is not JSON: " << e.what() << "\n" << r.out << "\nstderr: " << r.err;
    return json();
  }
}

inline std::size_t lineCount(const fs::path& path) {
  std::ifstream in(path);
  std::size_t lines = 0;
  std::string line;
  while (std::getline(in, line)) lines += line.empty() ? 0 : 1;
  return lines;
}

// Caps the address space of this test process and so of every `stewart` it
// starts while the object lives: a program that allocates without bound (a
// reader taking /dev/zero for a file) fails at the cap within seconds instead
// of filling the machine's memory.
class ScopedAddressSpaceLimit {
 public:
  explicit ScopedAddressSpaceLimit(rlim_t bytes) {
    ::getrlimit(RLIMIT_AS, &saved_);
    struct rlimit limited = saved_;
    limited.rlim_cur = saved_.rlim_max == RLIM_INFINITY ? bytes : std::min(bytes, saved_.rlim_max);
    ::setrlimit(RLIMIT_AS, &limited);
  }
  ~ScopedAddressSpaceLimit() { ::setrlimit(RLIMIT_AS, &saved_); }
  ScopedAddressSpaceLimit(const ScopedAddressSpaceLimit&) = delete;
  ScopedAddressSpaceLimit& operator=(const ScopedAddressSpaceLimit&) = delete;

 private:
  struct rlimit saved_ {};
};

}  // namespace stewart::test::cli
