// The GUI's project document: undo/redo snapshots, merged field edits, the
// dirty state, atomic saves and invalid edits that keep the last valid model.

#include "app/workbench/document.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "engine/core/error.hpp"
#include "tests/test_support.hpp"

namespace stewart::workbench {
namespace {

namespace fs = std::filesystem;

fs::path example() {
  return test::exampleProject("dlr_8dof.json");
}

fs::path freshDir(const std::string& name) {
  return test::freshTestDir("workbench", name);
}

constexpr const char* kRadius = "/platform/geometry/base_radius";

double radius(const ProjectDocument& d) {
  return d.json()["platform"]["geometry"]["base_radius"].get<double>();
}

TEST(ProjectDocument, OpensCompilesAndIsClean) {
  const ProjectDocument d = ProjectDocument::open(example());
  ASSERT_TRUE(d.project());
  EXPECT_TRUE(d.validationError().empty());
  EXPECT_FALSE(d.dirty());
  EXPECT_EQ(d.project()->model.legCount(), 6);
  EXPECT_EQ(d.displayName(), "dlr_8dof.json");
}

TEST(ProjectDocument, UndoAndRedoRestoreEveryEditAndTheCleanState) {
  ProjectDocument d = ProjectDocument::open(example());
  d.setValue(kRadius, 1.9);
  d.endMerge();
  d.setValue("/platform/geometry/platform_radius", 1.1);
  EXPECT_TRUE(d.dirty());
  EXPECT_DOUBLE_EQ(radius(d), 1.9);
  EXPECT_DOUBLE_EQ(d.project()->model.legs[0].base.head<2>().norm(), 1.9);
  d.undo();
  EXPECT_DOUBLE_EQ(d.json()["platform"]["geometry"]["platform_radius"].get<double>(), 1.2);
  d.undo();
  EXPECT_DOUBLE_EQ(radius(d), 1.8);
  EXPECT_FALSE(d.dirty()) << "back at the saved document";
  EXPECT_FALSE(d.canUndo());
  EXPECT_DOUBLE_EQ(d.project()->model.legs[0].base.head<2>().norm(), 1.8);
  d.redo();
  EXPECT_DOUBLE_EQ(radius(d), 1.9);
  EXPECT_TRUE(d.dirty());
  EXPECT_TRUE(d.canRedo());
  d.setValue(kRadius, 2.0);  // a new edit drops the redo branch
  EXPECT_FALSE(d.canRedo());
}

TEST(ProjectDocument, TypingIntoOneFieldIsOneUndoStep) {
  ProjectDocument d = ProjectDocument::open(example());
  for (double v : {1.7, 1.72, 1.725}) d.setValue(kRadius, v);
  d.endMerge();
  EXPECT_DOUBLE_EQ(radius(d), 1.725);
  d.undo();
  EXPECT_DOUBLE_EQ(radius(d), 1.8);
  EXPECT_FALSE(d.canUndo());
}

TEST(ProjectDocument, AnInvalidEditKeepsTheValueTheMessageAndTheLastValidModel) {
  ProjectDocument d = ProjectDocument::open(example());
  d.setValue(kRadius, -1.0);
  EXPECT_DOUBLE_EQ(radius(d), -1.0);
  EXPECT_NE(d.validationError().find("base_radius"), std::string::npos) << d.validationError();
  ASSERT_TRUE(d.project());
  EXPECT_DOUBLE_EQ(d.project()->model.legs[0].base.head<2>().norm(), 1.8);
  EXPECT_LT(d.compiledRevision(), d.revision());
  d.undo();
  EXPECT_TRUE(d.validationError().empty());
  EXPECT_EQ(d.compiledRevision(), d.revision());
}

TEST(ProjectDocument, SaveAsWritesAtomicallyAndMarksClean) {
  const fs::path dir = freshDir("save_as");
  ProjectDocument d = ProjectDocument::open(example());
  d.setValue(kRadius, 1.25);
  d.saveAs(dir / "copy.json");
  EXPECT_FALSE(d.dirty());
  EXPECT_EQ(d.path(), dir / "copy.json");
  EXPECT_DOUBLE_EQ(readJsonFile(dir / "copy.json")["platform"]["geometry"]["base_radius"].get<double>(), 1.25);
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1) << "no temporary file left behind";
  d.undo();
  EXPECT_TRUE(d.dirty()) << "undoing past the save makes it dirty again";
}

TEST(ProjectDocument, AFailedSaveKeepsTheDocumentDirtyAndNamesTheFile) {
  ProjectDocument d = ProjectDocument::open(example());
  d.setValue(kRadius, 1.25);
  try {
    d.saveAs("/nonexistent-folder/x.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-folder/x.json"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(d.dirty());
  EXPECT_EQ(d.path(), example());
}

TEST(ProjectDocument, SaveWithoutAPathIsAnError) {
  ProjectDocument d(newProjectDocument());
  d.compile();
  EXPECT_THROW(d.save(), InputError);
}

TEST(ProjectDocument, TheNewProjectTemplateCompiles) {
  ProjectDocument d(newProjectDocument());
  d.compile();
  EXPECT_TRUE(d.validationError().empty()) << d.validationError();
  ASSERT_TRUE(d.project());
  EXPECT_EQ(d.project()->model.legCount(), 6);
}

}  // namespace
}  // namespace stewart::workbench
