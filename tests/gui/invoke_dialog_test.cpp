// The invoke dialog's sliders (thesis 5.7, Figure 5.8a) through the API the dialog calls:
// InvokeDialog::rangeOf (what each slider offers) and Document::setCompetenceParam (what releasing
// it writes), on the shipped drinking competence. Headless: no window is opened.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "agents/scene/document.h"
#include "comms/error.h"
#include "gui/invoke_dialog.h"

namespace gp {
namespace {

const std::string kDrink = std::string(GEPPETTO_SOURCE_DIR) + "/motions/competences/drink.json";

std::string writeScene(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "gp_invoke_dialog_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << R"({"format": "geppetto-scene/1", "fps": 25, "frames": 50,
    "objects": [{"id": "can", "shape": {"box": [0.06, 0.12, 0.06]}, "position": [0.3, 0.8, 0.4]}],
    "actors": [{"id": "anna", "position": [0, 0, 0],
                "competences": [{"time": 0.2, "file": ")" << kDrink << R"(", "contacts": {"can": "can"}}]}]})";
  std::filesystem::remove(Document::sidecarPath(path));
  return path;
}

const CompetenceInvocationDesc& invocation(const Document& d) { return d.scene().actors.at(0).competences.at(0); }

TEST(InvokeDialog, SlidersAreRangedByTheDesignerAndStartAtTheStandardValue) {
  const Competence c = loadCompetence(kDrink);
  const int reach = c.periodIndex("reach"), drink = c.periodIndex("drink");
  // drink.json: monitor_interval of the can in [0.5, 10] s, standard 1.5 (the parameter's own range is [0.1, 60]).
  const auto r = gui::InvokeDialog::rangeOf(c, reach, *findCompetenceParam("monitor_interval"), "can");
  EXPECT_DOUBLE_EQ(r.lo, 0.5);
  EXPECT_DOUBLE_EQ(r.hi, 10);
  EXPECT_DOUBLE_EQ(r.start, 1.5);
  EXPECT_FALSE(r.fixed);
  // look at the friend starts at 0.5 in reach, 0.4 in lift: one slider per period.
  EXPECT_DOUBLE_EQ(gui::InvokeDialog::rangeOf(c, reach, *findCompetenceParam("look"), "friend").start, 0.5);
  EXPECT_DOUBLE_EQ(gui::InvokeDialog::rangeOf(c, c.periodIndex("lift"), *findCompetenceParam("look"), "friend").start, 0.4);
  // No constraint: the parameter's own range and default.
  const auto free = gui::InvokeDialog::rangeOf(c, reach, *findCompetenceParam("monitor_stop"), "can");
  EXPECT_DOUBLE_EQ(free.lo, 0);
  EXPECT_DOUBLE_EQ(free.hi, 1);
  EXPECT_DOUBLE_EQ(free.start, 0);
  // Fixed: shown with its value, no range to slide in.
  const auto fixed = gui::InvokeDialog::rangeOf(c, drink, *findCompetenceParam("head_still"), "");
  EXPECT_TRUE(fixed.fixed);
  EXPECT_DOUBLE_EQ(fixed.start, 1);
  EXPECT_DOUBLE_EQ(fixed.lo, fixed.hi);
}

TEST(InvokeDialog, TheSliderWritesTheParameterItNamesClampedToTheDesignersRange) {
  auto d = Document::open(writeScene("write.json"));
  EXPECT_DOUBLE_EQ(d->setCompetenceParam("anna", 0, "reach", "monitor_interval", "can", 3.25), 3.25);
  EXPECT_EQ(invocation(*d).contactParams.at("reach").at("can").at("monitor_interval"), 3.25);
  // Only that one: the other contact, the other periods and the per-period table are untouched.
  EXPECT_EQ(invocation(*d).contactParams.size(), 1u);
  EXPECT_EQ(invocation(*d).contactParams.at("reach").size(), 1u);
  EXPECT_TRUE(invocation(*d).params.empty());
  // Beyond the designer's maximum (10 s, inside the parameter's own 60 s): clamped to 10.
  EXPECT_DOUBLE_EQ(d->setCompetenceParam("anna", 0, "reach", "monitor_interval", "can", 25), 10);
  EXPECT_EQ(invocation(*d).contactParams.at("reach").at("can").at("monitor_interval"), 10);
  EXPECT_DOUBLE_EQ(d->setCompetenceParam("anna", 0, "reach", "monitor_interval", "can", 0.2), 0.5);
  // No designer bound: the parameter's own range ([0, 1] for a probability).
  EXPECT_DOUBLE_EQ(d->setCompetenceParam("anna", 0, "lift", "monitor_stop", "friend", 7), 1);
  EXPECT_EQ(invocation(*d).contactParams.at("lift").at("friend").at("monitor_stop"), 1);
  // A per-period parameter goes to params: face_forward is a whole number (a flag), rounded.
  EXPECT_DOUBLE_EQ(d->setCompetenceParam("anna", 0, "lift", "face_forward", "", 0.8), 1);
  EXPECT_EQ(invocation(*d).params.at("lift").at("face_forward"), 1);
}

TEST(InvokeDialog, AFixedParameterCannotChangeAndBadNamesChangeNothing) {
  auto d = Document::open(writeScene("fixed.json"));
  const SceneDescription before = d->scene();
  const size_t history = d->historySize();
  EXPECT_THROW(d->setCompetenceParam("anna", 0, "drink", "head_still", "", 0), Error);
  EXPECT_THROW(d->setCompetenceParam("anna", 0, "reach", "glance", "can", 0), Error);
  EXPECT_THROW(d->setCompetenceParam("anna", 0, "reach", "hold", "can", 1), Error);
  EXPECT_THROW(d->setCompetenceParam("anna", 0, "sip", "look", "can", 0.5), Error);            // no such period
  EXPECT_THROW(d->setCompetenceParam("anna", 0, "reach", "keep_still", "", 0.5), Error);       // no such parameter
  EXPECT_THROW(d->setCompetenceParam("anna", 0, "reach", "look", "bottle", 0.5), Error);       // no such contact
  EXPECT_THROW(d->setCompetenceParam("anna", 0, "reach", "look", "", 0.5), Error);             // per contact
  EXPECT_THROW(d->setCompetenceParam("anna", 0, "reach", "head_still", "can", 1), Error);      // not per contact
  EXPECT_THROW(d->setCompetenceParam("anna", 1, "reach", "look", "can", 0.5), Error);          // no invocation 1
  EXPECT_THROW(d->setCompetenceParam("bob", 0, "reach", "look", "can", 0.5), Error);
  EXPECT_THROW(d->setCompetenceParam("anna", 0, "reach", "look", "can", std::nan("")), Error);
  EXPECT_EQ(d->scene().actors.at(0).competences, before.actors.at(0).competences);
  EXPECT_EQ(d->historySize(), history);
  EXPECT_FALSE(d->dirty());
}

TEST(InvokeDialog, UndoAndRedoRestoreTheValueAndTheSavedSceneCarriesIt) {
  const std::string path = writeScene("undo.json");
  auto d = Document::open(path);
  d->setCompetenceParam("anna", 0, "reach", "look", "can", 0.9);
  d->setCompetenceParam("anna", 0, "reach", "look", "can", 0.25);
  EXPECT_NE(d->undoLabel().find("look (can) in reach"), std::string::npos) << d->undoLabel();
  d->undo();
  EXPECT_EQ(invocation(*d).contactParams.at("reach").at("can").at("look"), 0.9);
  d->undo();
  EXPECT_TRUE(invocation(*d).contactParams.empty());  // back to the designer's standard value
  EXPECT_FALSE(d->dirty());
  d->redo();
  d->redo();
  EXPECT_EQ(invocation(*d).contactParams.at("reach").at("can").at("look"), 0.25);
  d->setCompetenceParam("anna", 0, "lift", "face_forward", "", 1);
  d->save();
  // The scene file holds them (contact_params / params of the invocation), and they come back.
  const SceneDescription again = loadScene(path);
  const CompetenceInvocationDesc& inv = again.actors.at(0).competences.at(0);
  EXPECT_EQ(inv.contactParams.at("reach").at("can").at("look"), 0.25);
  EXPECT_EQ(inv.params.at("lift").at("face_forward"), 1);
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("contact_params"), std::string::npos);
  auto reopened = Document::open(path);
  EXPECT_EQ(invocation(*reopened), inv);
}

}  // namespace
}  // namespace gp
