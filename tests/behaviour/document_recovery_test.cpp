// Autosave and recovery (issue 10): an animator who edits and then loses the process (a crash, a
// kill) finds the work in a recovery copy next to the scene, restores it, and gets the same
// animation bit for bit; saving removes the copy; nothing is written while nothing changed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "agents/scene/document.h"

namespace gp {
namespace {

namespace fs = std::filesystem;

const char* kRecoveryScene = R"({"format": "geppetto-scene/1", "fps": 25, "frames": 80, "seed": 3,
  "objects": [{"id": "can", "shape": {"box": [0.1, 0.1, 0.1]}, "position": [1, 0, 2], "features": {"interest": 0.4}}],
  "actors": [{"id": "anna", "position": [0, 0, 0]}]})";

struct TempScene {
  fs::path dir, file;
  TempScene() {
    dir = fs::temp_directory_path() / ("gp_recovery_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
    file = dir / "shot.json";
    std::ofstream(file) << kRecoveryScene;
  }
  ~TempScene() { fs::remove_all(dir); }
};

std::vector<std::vector<uint8_t>> states(Document& d) {
  std::vector<std::vector<uint8_t>> out;
  for (int f : {0, 20, 40, 79}) {
    d.sim().timeline().goTo(f);
    out.push_back(d.sim().timeline().captureState());
  }
  return out;
}

TEST(DocumentRecovery, AutosaveWritesOnlyWhenChangedAndAfterTheInterval) {
  TempScene t;
  auto d = Document::open(t.file.string());
  EXPECT_FALSE(d->dirty());
  EXPECT_FALSE(d->autosave(100.0, 30.0)) << "a clean document writes nothing";
  EXPECT_FALSE(Document::hasRecovery(t.file.string()));
  d->moveObject("can", 10, {2, 0, 2});
  EXPECT_TRUE(d->dirty());
  EXPECT_FALSE(d->autosave(105.0, 30.0)) << "the interval counts from the first call (then from the last copy)";
  EXPECT_TRUE(d->autosave(131.0, 30.0));
  EXPECT_TRUE(Document::hasRecovery(t.file.string()));
  EXPECT_EQ(Document::recoveryPath(t.file.string()), (t.dir / "shot.recovery.json").string());
  EXPECT_FALSE(d->autosave(200.0, 30.0)) << "nothing changed since the copy";
  d->undo();
  EXPECT_FALSE(d->dirty()) << "undo back to the saved state: clean again";
  d->redo();
  EXPECT_TRUE(d->autosave(300.0, 30.0));
  // The scene file itself was never touched by autosave.
  std::ifstream in(t.file);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), kRecoveryScene);
}

TEST(DocumentRecovery, AfterACrashTheRestoredDocumentGivesTheSameAnimation) {
  TempScene t;
  std::vector<std::vector<uint8_t>> edited;
  {
    auto d = Document::open(t.file.string());
    d->moveObject("can", 10, {2, 0, 2});
    d->setComm("actors.anna.attention.look_forward", 5, 0.2);
    d->addDestination("anna", {0, 0, 3});
    edited = states(*d);
    ASSERT_TRUE(d->autosave(0.0, 1e-9) || d->autosave(1.0, 1e-9));
    // The process dies here: the Document is destroyed without saving (nothing on exit cleans up).
  }
  ASSERT_TRUE(Document::hasRecovery(t.file.string()));
  auto d = Document::open(t.file.string());
  EXPECT_NE(states(*d), edited) << "the scene file does not have the edits";
  const uint64_t gen = d->generation();
  d->restoreRecovery();
  EXPECT_GT(d->generation(), gen) << "the viewer must drop pointers into the old simulation";
  EXPECT_EQ(d->path(), t.file.string()) << "saving goes to the real file, not the copy";
  EXPECT_TRUE(d->dirty());
  EXPECT_EQ(states(*d), edited);
  d->save();
  EXPECT_FALSE(d->dirty());
  EXPECT_FALSE(Document::hasRecovery(t.file.string())) << "saved: the copy is no longer needed";
  auto again = Document::open(t.file.string());
  EXPECT_EQ(states(*again), edited);
}

TEST(DocumentRecovery, ABrokenRecoveryCopyIsReportedAndChangesNothing) {
  TempScene t;
  auto d = Document::open(t.file.string());
  d->moveObject("can", 10, {2, 0, 2});
  const auto before = states(*d);
  std::ofstream(Document::recoveryPath(t.file.string())) << "{\"format\": \"geppetto-scene/1\", \"frames\": ";
  try {
    d->restoreRecovery();
    FAIL() << "a truncated recovery copy must be refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("shot.recovery.json"), std::string::npos) << e.what();
  }
  EXPECT_EQ(states(*d), before);
  EXPECT_TRUE(d->canUndo()) << "the edit history is still there";
  d->discardRecovery();
  EXPECT_FALSE(Document::hasRecovery(t.file.string()));
}

}  // namespace
}  // namespace gp
