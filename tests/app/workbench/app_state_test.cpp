// The GUI application's state without a GUI: queued commands applied once
// per frame, background jobs (progress, cancel, errors into the log),
// autosave and recovery, the discard prompt, motions and the timeline.

#include "app/workbench/app_state.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <thread>

#include "tests/test_support.hpp"

namespace stewart::workbench {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

fs::path example() {
  return test::exampleProject("dlr_8dof.json");
}

fs::path freshDir(const std::string& name) {
  return test::freshTestDir("workbench", name);
}

TEST(AppState, QueuedEditsApplyOnlyWhenTheFrameAppliesThem) {
  AppState s(freshDir("queue"));
  ASSERT_TRUE(s.openProject(example()));
  s.queueSetValue("/platform/geometry/base_radius", 1.9);
  EXPECT_DOUBLE_EQ(s.document.json()["platform"]["geometry"]["base_radius"].get<double>(), 1.8);
  EXPECT_EQ(s.queuedCount(), 1u);
  s.applyQueued();
  EXPECT_DOUBLE_EQ(s.document.json()["platform"]["geometry"]["base_radius"].get<double>(), 1.9);
  s.queueUndo();
  s.applyQueued();
  EXPECT_DOUBLE_EQ(s.document.json()["platform"]["geometry"]["base_radius"].get<double>(), 1.8);
  EXPECT_TRUE(s.log.contains("undo: set /platform/geometry/base_radius"));
}

TEST(AppState, ACommandThatThrowsIsLoggedNotFatal) {
  AppState s(freshDir("throwing"));
  s.queue("broken", [](AppState&) { throw std::runtime_error("boom"); });
  s.applyQueued();
  EXPECT_TRUE(s.log.contains("broken: boom"));
  EXPECT_EQ(s.log.count(LogLevel::Error), 1);
}

TEST(AppState, OpeningAMissingFileKeepsTheDocumentAndLogsWhy) {
  AppState s(freshDir("missing"));
  ASSERT_TRUE(s.openProject(example()));
  EXPECT_FALSE(s.openProject("/no/such/project.json"));
  EXPECT_EQ(s.document.path(), example());
  EXPECT_TRUE(s.log.contains("/no/such/project.json"));
}

TEST(AppState, DiscardingAskFirstWhenDirty) {
  AppState s(freshDir("discard"));
  ASSERT_TRUE(s.openProject(example()));
  bool ran = false;
  s.requestDiscarding("quit", [&](AppState&) { ran = true; });
  EXPECT_TRUE(ran) << "a clean document needs no prompt";
  ran = false;
  s.document.setValue("/platform/geometry/base_radius", 1.3);
  s.requestDiscarding("quit", [&](AppState&) { ran = true; });
  EXPECT_FALSE(ran);
  ASSERT_TRUE(s.pending_discard.has_value());
  EXPECT_EQ(s.pending_discard->what, "quit");
}

TEST(AppState, AutosaveWritesWhenDirtyAndRecoveryRestoresTheEdit) {
  const fs::path state_dir = freshDir("autosave");
  {
    AppState s(state_dir);
    ASSERT_TRUE(s.openProject(example()));
    EXPECT_FALSE(s.autosaveIfDue(0s)) << "nothing to save while clean";
    s.document.setValue("/platform/geometry/base_radius", 1.33);
    EXPECT_TRUE(s.autosaveIfDue(0s));
    EXPECT_FALSE(s.autosaveIfDue(0s)) << "unchanged since the last autosave";
    // The session "crashes" here: no save, no discard.
  }
  AppState next(state_dir);
  ASSERT_TRUE(next.openProject(example()));
  ASSERT_TRUE(next.recovery_offer.has_value());
  EXPECT_DOUBLE_EQ(next.recovery_offer->document["platform"]["geometry"]["base_radius"].get<double>(), 1.33);
  next.acceptRecovery();
  EXPECT_DOUBLE_EQ(next.document.json()["platform"]["geometry"]["base_radius"].get<double>(), 1.33);
  EXPECT_TRUE(next.document.dirty());
  EXPECT_EQ(next.document.path(), example());
  // Saving elsewhere clears the autosave of the original.
  ASSERT_TRUE(next.saveAs(state_dir / "recovered.json"));
  EXPECT_FALSE(next.autosaves.find(example()).has_value());
}

TEST(AppState, TheNewestAutosaveIsFoundWithoutAProject) {
  const fs::path state_dir = freshDir("newest");
  AutosaveStore store(state_dir / "autosave");
  ASSERT_FALSE(store.write({}, newProjectDocument()).has_value());
  const auto newest = store.newest();
  ASSERT_TRUE(newest.has_value());
  EXPECT_TRUE(newest->project_path.empty());
  store.remove({});
  EXPECT_FALSE(store.newest().has_value());
}

TEST(RecentFiles, KeepsTheLastTenNewestFirstWithoutDuplicates) {
  const fs::path dir = freshDir("recent");
  {
    RecentFiles recent(dir / "recent.json");
    for (int i = 0; i < 12; ++i) {
      std::string name = "p";  // appended in steps: g++ 12 warns falsely (-Wrestrict) on "p" + ...
      name += std::to_string(i);
      name += ".json";
      recent.add(dir / name);
    }
    recent.add(dir / "p5.json");
  }
  RecentFiles reloaded(dir / "recent.json");
  ASSERT_EQ(reloaded.paths().size(), RecentFiles::kMax);
  EXPECT_EQ(reloaded.paths()[0].filename(), "p5.json");
  EXPECT_EQ(reloaded.paths()[1].filename(), "p11.json");
}

TEST(BackgroundJobs, ReportProgressApplyResultsOnPollAndCancel) {
  AppState s(freshDir("jobs"));
  std::atomic<bool> release{false};
  const int id = s.jobs.start("counting", [&](JobControl& c) -> JobFinish {
    c.setProgress(0.5);
    while (!c.cancelled() && !release) std::this_thread::sleep_for(1ms);
    const bool cancelled = c.cancelled();
    return [cancelled](AppState& st) { st.log.info(cancelled ? "was cancelled" : "ran to the end"); };
  });
  for (int i = 0; i < 1000 && s.jobs.running().front().progress < 0.5; ++i) std::this_thread::sleep_for(1ms);
  EXPECT_DOUBLE_EQ(s.jobs.running().front().progress, 0.5);
  EXPECT_TRUE(s.jobs.isRunning("counting"));
  EXPECT_EQ(s.jobs.poll(s), 0);
  s.jobs.cancel(id);
  s.jobs.waitAll();
  EXPECT_EQ(s.jobs.poll(s), 1);
  EXPECT_TRUE(s.log.contains("was cancelled"));
  EXPECT_FALSE(s.jobs.anyRunning());
}

TEST(BackgroundJobs, AnExceptionInAJobBecomesALoggedError) {
  AppState s(freshDir("job_error"));
  s.jobs.start("failing", [](JobControl&) -> JobFinish { throw std::runtime_error("no convergence"); });
  s.jobs.waitAll();
  s.jobs.poll(s);
  EXPECT_TRUE(s.log.contains("failing: no convergence"));
  EXPECT_EQ(s.log.count(LogLevel::Error), 1);
}

TEST(BackgroundJobs, ResultsOfAnEarlierProjectAreDroppedWhenAnotherOpens) {
  AppState s(freshDir("job_generation"));
  ASSERT_TRUE(s.openProject(example()));
  std::atomic<bool> release{false};
  s.jobs.start("slow", [&](JobControl&) -> JobFinish {
    while (!release) std::this_thread::sleep_for(1ms);
    return [](AppState& st) { st.log.info("applied the old result"); };
  });
  s.newProject();  // cancels it; its result must not reach the new document
  release = true;
  s.jobs.waitAll();
  s.jobs.poll(s);
  EXPECT_FALSE(s.log.contains("applied the old result"));
  EXPECT_TRUE(s.log.contains("slow: result dropped"));
}

TEST(Motion, InterpolatesPosesAndAnglesAndLoopsTheTimeline) {
  Motion m;
  m.times = {0.0, 1.0, 2.0};
  m.poses = {Pose::Zero(), Pose::Constant(1.0), Pose::Constant(3.0)};
  m.axis_angles = {{0.0}, {1.0}, {2.0}};
  const SceneState at = m.stateAt(1.5);
  EXPECT_DOUBLE_EQ(at.pose[0], 2.0);
  EXPECT_DOUBLE_EQ(at.axis_angles[0], 1.5);
  EXPECT_EQ(m.sampleAt(-1.0), 0);
  EXPECT_EQ(m.sampleAt(5.0), 2);
  Timeline t;
  t.playing = true;
  t.time = 1.9;
  t.advance(m, 0.2);
  EXPECT_DOUBLE_EQ(t.time, 0.0) << "loops to the start";
  t.loop = false;
  t.time = 1.9;
  t.advance(m, 0.2);
  EXPECT_DOUBLE_EQ(t.time, 2.0);
  EXPECT_FALSE(t.playing);
}

// A copy of the example in a fresh folder (saves must not touch the repository's file).
fs::path copyOfExample(const fs::path& dir) {
  const fs::path copy = dir / "p.json";
  fs::copy_file(example(), copy, fs::copy_options::overwrite_existing);
  return copy;
}

std::string textOf(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(AppState, AReadOnlyProjectIsReplacedOnlyWhenTheUserSaysSo) {
  const fs::path dir = freshDir("read_only");
  const fs::path file = copyOfExample(dir);
  const fs::perms read_only = fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read;
  fs::permissions(file, read_only);
  AppState s(dir / "state");
  ASSERT_TRUE(s.openProject(file));
  EXPECT_TRUE(s.document_read_only);
  EXPECT_TRUE(s.log.contains("is read-only"));
  const std::string before = textOf(file);
  s.document.setValue("/platform/geometry/base_radius", 1.3);

  EXPECT_FALSE(s.save());
  ASSERT_TRUE(s.save_failure.has_value());
  EXPECT_TRUE(s.save_failure->read_only);
  EXPECT_EQ(s.save_failure->path, file);
  EXPECT_NE(s.save_failure->message.find("read-only"), std::string::npos) << s.save_failure->message;
  EXPECT_EQ(textOf(file), before) << "a read-only project was overwritten without a word";
  EXPECT_TRUE(s.document.dirty());

  ASSERT_TRUE(s.save(/*overwrite_read_only=*/true));
  EXPECT_FALSE(s.save_failure.has_value());
  EXPECT_FALSE(s.document.dirty());
  EXPECT_NE(textOf(file), before);
  EXPECT_EQ(fs::status(file).permissions() & fs::perms::all, read_only) << "the file keeps its mode";
}

TEST(AppState, SavingThroughALinkUpdatesTheLinkedProjectAndTheLinkStays) {
  const fs::path dir = freshDir("link");
  fs::create_directories(dir / "real");
  const fs::path real = copyOfExample(dir / "real");
  fs::create_symlink("real/p.json", dir / "link.json");
  AppState s(dir / "state");
  ASSERT_TRUE(s.openProject(dir / "link.json"));
  s.document.setValue("/platform/geometry/base_radius", 1.3);
  ASSERT_TRUE(s.save());
  EXPECT_TRUE(fs::is_symlink(dir / "link.json"));
  EXPECT_DOUBLE_EQ(readJsonFile(real)["platform"]["geometry"]["base_radius"].get<double>(), 1.3);
}

TEST(AppState, TemporaryFilesOfACrashedGuiAreRemovedAtStartAndOnOpen) {
  const fs::path dir = freshDir("crashed");
  const fs::path file = copyOfExample(dir);
  const long dead = test::deadPid();
  ASSERT_GT(dead, 0);
  const std::string suffix = ".stewart-tmp-" + std::to_string(dead) + "-1";
  fs::create_directories(dir / "state" / "autosave");
  const fs::path leftovers[] = {dir / ("p.json.tmp-" + std::to_string(dead)), dir / (".p.json" + suffix),
                                dir / "state" / (".recent.json" + suffix),
                                dir / "state" / "autosave" / (".p-0123.json" + suffix)};
  for (const fs::path& f : leftovers) std::ofstream(f) << "{";
  AppState s(dir / "state");
  ASSERT_TRUE(s.openProject(file));
  for (const fs::path& f : leftovers) EXPECT_FALSE(fs::exists(f)) << f;
  EXPECT_TRUE(fs::exists(file));
}

}  // namespace
}  // namespace stewart::workbench
