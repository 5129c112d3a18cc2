// Outputs that cannot hurt the user (issue 14, cases 1-5), through the real
// `stewart` binary: no output over a project input or a non-regular file, a
// locked results folder, results.json that says "running" until the run ends,
// stale files listed, output names checked at load.

#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <functional>
#include <set>

#include "engine/core/folder_lock.hpp"
#include "tests/app/cli_support.hpp"

extern char** environ;

namespace stewart::test::cli {
namespace {

using ::testing::AnyOf;
using ::testing::HasSubstr;

// The 8-DOF example with only quick jobs: an ik job, a workspace and a trajectory (no figures needed).
json quickProject() {
  json doc = json::parse(readFile(project("dlr_8dof.json")));
  json jobs = json::array();
  for (const json& job : doc["jobs"])
    if (job["name"] == "ik_around_home" || job["name"] == "position_workspace" || job["name"] == "heave_sine")
      jobs.push_back(job);
  doc["jobs"] = jobs;
  return doc;
}

fs::path writeProject(const fs::path& dir, const json& doc, const std::string& name = "p.json") {
  const fs::path file = dir / name;
  std::ofstream(file) << doc.dump(2);
  return file;
}

// A running `stewart`, its stdout and stderr going to files.
struct Spawned {
  pid_t pid = -1;
  fs::path out, err;
};

Spawned spawnCli(const std::vector<std::string>& args, const fs::path& log_stem) {
  Spawned s;
  s.out = log_stem.string() + ".out";
  s.err = log_stem.string() + ".err";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, s.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, s.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const std::string binary = cliBinary();
  std::vector<char*> argv{const_cast<char*>(binary.c_str())};
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  if (posix_spawn(&s.pid, binary.c_str(), &actions, nullptr, argv.data(), environ) != 0) s.pid = -1;
  posix_spawn_file_actions_destroy(&actions);
  return s;
}

// The exit code, or -signal if a signal ended the process.
int waitFor(pid_t pid) {
  int status = 0;
  if (::waitpid(pid, &status, 0) != pid) return -1000;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

// Polls `ready` until it holds or the process ends (no deadline: the
// process's own progress bounds the wait). Returns true if `ready` held while
// the process was still running; `exit_code` is set if it ended.
bool waitUntil(pid_t pid, const std::function<bool()>& ready, int& exit_code) {
  for (;;) {
    if (ready()) return true;
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
      return false;
    }
    ::usleep(5000);
  }
}

json readJsonOrNull(const fs::path& file) {
  return json::parse(readFile(file), nullptr, /*allow_exceptions=*/false);
}

// Every line of a CSV has the header's number of cells (interleaved writes do not).
void expectWellFormedCsv(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  ASSERT_TRUE(std::getline(in, line)) << file;
  const auto cells = [](const std::string& l) { return std::count(l.begin(), l.end(), ',') + 1; };
  const auto expected = cells(line);
  std::size_t row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.find('"') != std::string::npos) continue;  // a quoted cell may hold commas
    ASSERT_EQ(cells(line), expected) << file << " row " << row;
  }
}

// A results.json that says ok agrees with the files beside it: each listed
// file exists and has the content of an undisturbed run of the same project.
void expectResultsAgreeWithFiles(const fs::path& dir, const fs::path& reference) {
  const json results = readJsonOrNull(dir / "results.json");
  ASSERT_TRUE(results.is_object()) << "results.json is not JSON";
  ASSERT_EQ(results["status"], "ok");
  for (const json& job : results["jobs"]) {
    ASSERT_EQ(job["status"], "ok") << job.dump();
    for (const json& file : job["files"]) {
      const fs::path path = dir / file.get<std::string>();
      ASSERT_TRUE(fs::exists(path)) << path;
      if (path.extension() == ".csv") expectWellFormedCsv(path);
      EXPECT_EQ(readFile(path), readFile(reference / file.get<std::string>())) << path;
    }
  }
}

std::vector<std::string> temporaryFilesIn(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.find(".tmp") != std::string::npos || name.find("stewart-tmp") != std::string::npos ||
        name.find(".part") != std::string::npos)
      names.push_back(name);
  }
  return names;
}

TEST(CliOutputs, Issue14Case01_WorkspaceRefusesToWriteOverItsProject) {
  const fs::path dir = scratchDir();
  const fs::path file = writeProject(dir, quickProject());
  const std::string before = readFile(file);
  const CliResult r = runCli({"workspace", file.string(), "--samples", "3", "--out", file.string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("--out: '" + file.string() + "' is an input of"));
  EXPECT_EQ(readFile(file), before) << "the project was replaced";
  // The same through another name of the same file.
  fs::create_symlink(file.filename(), dir / "alias.json");
  const CliResult alias =
      runCli({"workspace", file.string(), "--samples", "3", "--out", (dir / "alias.json").string()});
  EXPECT_EQ(alias.exit_code, 2) << alias.err;
  EXPECT_EQ(readFile(file), before);
}

TEST(CliOutputs, Issue14Case02_OutputsNeverReplaceADeviceAFifoOrAFolder) {
  const fs::path dir = scratchDir();
  const fs::path file = writeProject(dir, quickProject());
  std::vector<std::pair<fs::path, mode_t>> targets;
  if (::geteuid() == 0) {  // as in the issue: a copy of /dev/null (mknod n c 1 3)
    const fs::path node = dir / "n";
    ASSERT_EQ(::mknod(node.c_str(), S_IFCHR | 0666, makedev(1, 3)), 0);
    targets.emplace_back(node, S_IFCHR);
  }
  const fs::path fifo = dir / "fifo.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  targets.emplace_back(fifo, S_IFIFO);
  fs::create_directories(dir / "folder.csv");
  targets.emplace_back(dir / "folder.csv", S_IFDIR);
  for (const auto& [target, type] : targets) {
    for (const std::vector<std::string>& command :
         {std::vector<std::string>{"trajectory", file.string(), "--source", "heave_sine", "--out", target.string()},
          std::vector<std::string>{"simulate", file.string(), "--source", "heave_sine", "--out", target.string()},
          std::vector<std::string>{"workspace", file.string(), "--samples", "3", "--out", target.string()}}) {
      SCOPED_TRACE(command[0] + " --out " + target.string());
      const CliResult r = runCli(command);
      EXPECT_EQ(r.exit_code, 2) << r.err;
      EXPECT_THAT(r.err, HasSubstr("--out: '" + target.string() + "' is a"));
      struct stat st {};
      ASSERT_EQ(::lstat(target.c_str(), &st), 0);
      EXPECT_EQ(st.st_mode & S_IFMT, type) << "the target was replaced";
    }
  }
  // A render target that is a FIFO: refused before anything is drawn.
  const fs::path frame = dir / "frame.png";
  ASSERT_EQ(::mkfifo(frame.c_str(), 0644), 0);
  const CliResult render =
      runCli({"render", file.string(), "--source", "heave_sine", "--size", "64x64", "--out", frame.string()});
  EXPECT_EQ(render.exit_code, 2) << render.err;
  EXPECT_TRUE(fs::is_fifo(frame));
  EXPECT_TRUE(temporaryFilesIn(dir).empty());
}

TEST(CliOutputs, Issue14Case03_TwoRunsIntoOneFolderNeverCorruptEachOther) {
  const fs::path dir = scratchDir();
  const fs::path file = writeProject(dir, quickProject());
  const fs::path reference = dir / "reference";
  const CliResult alone = runCli({"run", file.string(), "--out", reference.string(), "--no-figures"});
  ASSERT_EQ(alone.exit_code, 0) << alone.err;
  // Two real processes at once, a few times: whichever way they meet, the
  // results that say ok are whole, and a loser is told why and exits 2.
  for (const std::string round : {"1", "2", "3"}) {
    SCOPED_TRACE("round " + round);
    const fs::path out = dir / ("shared_" + round);
    const std::vector<std::string> args{"run", file.string(), "--out", out.string(), "--no-figures"};
    const Spawned a = spawnCli(args, dir / ("a" + round));
    const Spawned b = spawnCli(args, dir / ("b" + round));
    ASSERT_GT(a.pid, 0);
    ASSERT_GT(b.pid, 0);
    const int code_a = waitFor(a.pid), code_b = waitFor(b.pid);
    for (const auto& [code, run] : {std::pair{code_a, &a}, std::pair{code_b, &b}}) {
      const std::string err = readFile(run->err);
      if (code == 0) continue;
      EXPECT_EQ(code, 2) << err;
      // The owner's name and pid, or, if the loser looked in the instant
      // between the owner taking the lock and writing who it is, no name.
      EXPECT_THAT(err, AnyOf(HasSubstr("--out: folder '" + out.string() + "' is in use by stewart run pid"),
                             HasSubstr("--out: folder '" + out.string() + "' is in use by another stewart process")));
      EXPECT_THAT(err, HasSubstr("wait for it or choose another --out"));
    }
    EXPECT_TRUE(code_a == 0 || code_b == 0) << "one of the two must have run";
    expectResultsAgreeWithFiles(out, reference);
    EXPECT_TRUE(temporaryFilesIn(out).empty());
    EXPECT_FALSE(fs::exists(out / ".stewart-run.lock")) << "released at the end";
  }
}

TEST(CliOutputs, Issue14Case03_ALockedFolderRefusesASecondRunAtOnceNamingTheOwner) {
  const fs::path dir = scratchDir();
  const fs::path file = writeProject(dir, quickProject());
  const fs::path out = dir / "out";
  fs::create_directories(out);
  {
    const FolderLock held(out, folderLockOwner("stewart run", "2024-05-01T12:00:00Z"), "--out");
    const CliResult r = runCli({"run", file.string(), "--out", out.string(), "--no-figures"});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_THAT(r.err, HasSubstr("folder '" + out.string() + "' is in use by stewart run pid " +
                                 std::to_string(::getpid()) + " since 2024-05-01T12:00:00Z"));
    EXPECT_FALSE(fs::exists(out / "results.json")) << "the loser writes nothing";
    const CliResult optimize = runCli({"optimize", file.string(), "--objective", "axis7", "--out", out.string()});
    EXPECT_EQ(optimize.exit_code, 2) << optimize.err;
    EXPECT_THAT(optimize.err, HasSubstr("is in use by stewart run pid"));
  }
  const CliResult after = runCli({"run", file.string(), "--out", out.string(), "--no-figures"});
  EXPECT_EQ(after.exit_code, 0) << after.err;
}

TEST(CliOutputs, Issue14Case04_AJobsSubsetListsTheEarlierFilesAsStale) {
  const fs::path dir = scratchDir();
  const fs::path file = writeProject(dir, quickProject());
  const fs::path out = dir / "out";
  ASSERT_EQ(runCli({"run", file.string(), "--out", out.string(), "--no-figures"}).exit_code, 0);
  const json first = readJsonOrNull(out / "results.json");
  const CliResult subset =
      runCli({"run", file.string(), "--out", out.string(), "--no-figures", "--jobs", "heave_sine"});
  ASSERT_EQ(subset.exit_code, 0) << subset.err;
  const json second = readJsonOrNull(out / "results.json");
  ASSERT_EQ(second["jobs"].size(), 1u);
  std::set<std::string> stale;
  for (const json& entry : second["stale_files"]) {
    stale.insert(entry["file"].get<std::string>());
    EXPECT_EQ(entry["run_started_utc"], first["started_utc"]);
  }
  EXPECT_EQ(stale, (std::set<std::string>{"ik_around_home_ik.csv", "position_workspace_workspace.csv"}));
  EXPECT_TRUE(fs::exists(out / "ik_around_home_ik.csv")) << "listed, never deleted";
  EXPECT_THAT(subset.err, HasSubstr("2 files from an earlier run"));
  EXPECT_THAT(readFile(out / "report.md"), HasSubstr("ik_around_home_ik.csv"));
  // Still listed (not silently dropped) by a third run that does not write them either.
  ASSERT_EQ(runCli({"run", file.string(), "--out", out.string(), "--no-figures", "--jobs", "heave_sine"}).exit_code, 0);
  EXPECT_EQ(readJsonOrNull(out / "results.json")["stale_files"].size(), 2u);
  // A full run writes them again: nothing is stale.
  ASSERT_EQ(runCli({"run", file.string(), "--out", out.string(), "--no-figures"}).exit_code, 0);
  EXPECT_TRUE(readJsonOrNull(out / "results.json")["stale_files"].empty());
}

TEST(CliOutputs, Issue14Case04_AKilledRunLeavesResultsThatSayRunning) {
  const fs::path dir = scratchDir();
  json doc = quickProject();
  // A job long enough to be killed in the middle of (a worst-case optimisation,
  // many seconds, far longer than a poll) between two quick ones.
  const json example = json::parse(readFile(project("dlr_8dof.json")));
  for (const json& job : example["jobs"])
    if (job["name"] == "worst_case_axis7") doc["jobs"].insert(doc["jobs"].begin() + 1, job);
  ASSERT_EQ(doc["jobs"].size(), 4u);
  const fs::path file = writeProject(dir, doc);
  const fs::path out = dir / "out";
  ASSERT_EQ(runCli({"run", file.string(), "--out", out.string(), "--no-figures", "--jobs", "heave_sine"}).exit_code, 0);

  const Spawned run = spawnCli({"run", file.string(), "--out", out.string(), "--no-figures"}, dir / "killed");
  ASSERT_GT(run.pid, 0);
  int exit_code = -1;
  const bool running = waitUntil(
      run.pid,
      [&] {
        const json now = readJsonOrNull(out / "results.json");
        return now.is_object() && now.value("status", "") == "running" && now.value("pid", 0L) == run.pid;
      },
      exit_code);
  ASSERT_TRUE(running) << "the run ended (exit " << exit_code << ") before its results.json said running:\n"
                       << readFile(run.err);
  ::kill(run.pid, SIGKILL);
  ASSERT_EQ(waitFor(run.pid), -SIGKILL);

  // What the killed run left says so: running, its own pid, its planned jobs.
  const json left = readJsonOrNull(out / "results.json");
  EXPECT_EQ(left["status"], "running");
  EXPECT_EQ(left["pid"], run.pid);
  bool planned = false;
  for (const json& job : left["jobs"])
    planned = planned || (job["name"] == "worst_case_axis7" && job.contains("planned_files"));
  EXPECT_TRUE(planned) << left.dump(2);

  // The next run is not blocked (the kernel dropped the lock) and reports the interruption.
  const CliResult next = runCli({"run", file.string(), "--out", out.string(), "--no-figures", "--jobs", "heave_sine"});
  ASSERT_EQ(next.exit_code, 0) << next.err;
  EXPECT_THAT(next.err, HasSubstr("was interrupted before it finished"));
  const json after = readJsonOrNull(out / "results.json");
  EXPECT_EQ(after["status"], "ok");
  EXPECT_EQ(after["previous_run"]["status"], "interrupted");
  EXPECT_EQ(after["previous_run"]["pid"], run.pid);
  EXPECT_TRUE(temporaryFilesIn(out).empty()) << "the killed run's temporary files were removed";
}

TEST(CliOutputs, Issue14Case05_OutputNamesAreCheckedAtLoad) {
  const fs::path dir = scratchDir();
  json doc = json::parse(readFile(project("dlr_8dof.json")));
  json video;
  for (const json& job : doc["jobs"])
    if (job["kind"] == "render") video = job;
  video["name"] = "clash";
  video["file"] = "results.json";
  video["size"] = {64, 64};
  json jobs = quickProject()["jobs"];
  jobs.push_back(video);
  doc["jobs"] = jobs;
  const fs::path file = writeProject(dir, doc);
  const CliResult validate = runCli({"validate", file.string()});
  EXPECT_EQ(validate.exit_code, 2) << validate.err;
  EXPECT_THAT(validate.err, HasSubstr("/jobs/3/file: job 'clash' writes 'results.json'"));
  const fs::path out = dir / "out";
  const CliResult run = runCli({"run", file.string(), "--out", out.string(), "--no-figures"});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_FALSE(fs::is_directory(out / "results.json")) << "a folder took the place of results.json";

  // Jobs "a/b" and "a_b" both wrote a_b_ik.csv.
  json clash = quickProject();
  json ik = clash["jobs"][0];
  ik["name"] = "a/b";
  clash["jobs"].push_back(ik);
  ik["name"] = "a_b";
  clash["jobs"].push_back(ik);
  const CliResult names = runCli({"validate", writeProject(dir, clash, "names.json").string()});
  EXPECT_EQ(names.exit_code, 2) << names.err;
  EXPECT_THAT(names.err, HasSubstr("/jobs/4/name: job 'a_b' writes 'a_b_ik.csv', which job 'a/b' (/jobs/3/name)"));
}

}  // namespace
}  // namespace stewart::test::cli
