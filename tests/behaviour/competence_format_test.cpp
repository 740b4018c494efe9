// Competence files and the designer's API (issue 7: structure, files, constraints, round trip).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "agents/competence/competence.h"
#include "agents/competence/competence_designer.h"
#include "comms/error.h"
#include "competence_test_util.h"

namespace gp {
namespace {

using test::repoPath;

std::string readText(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string errorOf(const std::string& text) {
  try {
    parseCompetenceText(text, "bad.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

const char* kMinimal = R"({"format": "geppetto-competence/1", "motion": "../drink.bvh",
  "contacts": [{"name": "can", "position": [0.25, 0.89, 0.36],
                "points": [{"effector": "left_hand", "time": 1.3, "offset": [0, -0.06, 0]}]},
               {"name": "friend", "position": [-0.6, 0, 1.5]}],
  "periods": [{"name": "reach", "start": 0, "contacts": {"can": {"look": {"min": 0.2, "standard": 0.5, "max": 0.9}}}},
              {"name": "lift", "start": 1.3, "params": {"head_still": {"fixed": 1}}}]})";

// The shipped competences are exactly what the designer's API saves (set GEPPETTO_WRITE_COMPETENCES=1
// to write them after changing a builder).
TEST(CompetenceFormat, ShippedFilesAreWhatTheDesignerSaves) {
  const bool write = std::getenv("GEPPETTO_WRITE_COMPETENCES") != nullptr;
  for (const auto& s : test::shippedCompetences()) {
    SCOPED_TRACE(s.file);
    CompetenceDesigner d = s.build();
    if (write) {
      std::filesystem::create_directories(std::filesystem::path(repoPath(s.file)).parent_path());
      d.save(repoPath(s.file));
    }
    const Competence loaded = loadCompetence(repoPath(s.file));
    EXPECT_EQ(loaded, d.competence());
    // Saving what was loaded gives the file back byte for byte.
    const std::string tmp = testing::TempDir() + "/shipped.json";
    saveCompetence(loaded, tmp);
    EXPECT_EQ(readText(tmp), readText(repoPath(s.file)));
  }
}

TEST(CompetenceFormat, RoundTripIsExact) {
  const Competence c = parseCompetenceText(kMinimal, "min.json");
  ASSERT_EQ(c.contacts.size(), 2u);
  EXPECT_TRUE(c.contacts[1].secondary());
  EXPECT_FLOAT_EQ(c.contacts[0].position.z, 0.36f);
  const nlohmann::json once = competenceToJson(c);
  const Competence back = parseCompetence(once, "again.json");
  EXPECT_EQ(back, c);
  EXPECT_EQ(competenceToJson(back).dump(), once.dump());
  // Floats are written in their shortest form (what was typed), not as widened doubles.
  EXPECT_NE(once.dump().find("0.36"), std::string::npos);
  EXPECT_EQ(once.dump().find("0.3600000"), std::string::npos);
}

TEST(CompetenceFormat, ConstraintsAreCheckedAndUserValuesClamped) {
  const Competence c = parseCompetenceText(kMinimal, "min.json");
  const ParamConstraint k = c.constraint(0, "look", "can");
  EXPECT_DOUBLE_EQ(c.value(0, "look", "can"), 0.5);
  EXPECT_DOUBLE_EQ(k.clampUser(1.0), 0.9);
  EXPECT_DOUBLE_EQ(k.clampUser(0.0), 0.2);
  EXPECT_DOUBLE_EQ(k.clampUser(0.4), 0.4);
  const ParamConstraint f = c.constraint(1, "head_still");
  EXPECT_DOUBLE_EQ(f.clampUser(0.0), 1.0);  // fixed: the user cannot change it
  // Absent: the table's default.
  EXPECT_DOUBLE_EQ(c.value(1, "look", "friend"), 0.0);
  EXPECT_DOUBLE_EQ(c.value(0, "min_distance", "can"), -10.0);
}

TEST(CompetenceFormat, ErrorsNameFilePathAndReason) {
  auto with = [](const std::string& from, const std::string& to) {
    std::string t = kMinimal;
    const size_t i = t.find(from);
    EXPECT_NE(i, std::string::npos) << from;
    return t.replace(i, from.size(), to);
  };
  std::string e = errorOf(with(R"("min": 0.2, "standard": 0.5)", R"("min": 0.6, "standard": 0.5)"));
  EXPECT_NE(e.find("bad.json: periods[0].contacts.can.look: standard 0.5 < min 0.6"), std::string::npos) << e;
  e = errorOf(with(R"({"fixed": 1})", R"({"fixed": 1, "min": 0})"));
  EXPECT_NE(e.find("periods[1].params.head_still: a fixed value excludes"), std::string::npos) << e;
  e = errorOf(with(R"("start": 1.3)", R"("start": 0)"));
  EXPECT_NE(e.find("periods[1].start: periods must start in strictly increasing order"), std::string::npos) << e;
  e = errorOf(with(R"("effector": "left_hand")", R"("effector": "left_elbow")"));
  EXPECT_NE(e.find("contacts[0].points[0].effector: 'left_elbow'"), std::string::npos) << e;
  e = errorOf(with(R"("contacts": {"can")", R"("contacts": {"cup")"));
  EXPECT_NE(e.find("periods[0].contacts.cup: no contact of that name"), std::string::npos) << e;
  e = errorOf(with(R"("look": {"min")", R"("luck": {"min")"));
  EXPECT_NE(e.find("periods[0].contacts.can.luck: unknown parameter"), std::string::npos) << e;
  e = errorOf(with(R"("head_still": {"fixed": 1})", R"("head_still": {"fixed": 0.5})"));
  EXPECT_NE(e.find("must be a whole number"), std::string::npos) << e;
  e = errorOf(with(R"("name": "friend")", R"("name": "can")"));
  EXPECT_NE(e.find("contacts[1].name: contact 'can' is declared twice"), std::string::npos) << e;
  e = errorOf(with(R"("look": {"min": 0.2)", R"("look": {"min": 1.2)"));
  EXPECT_NE(e.find("outside [0, 1]"), std::string::npos) << e;
  e = errorOf(with(R"("motion")", R"("motoin")"));
  EXPECT_NE(e.find("bad.json: motoin: unknown key"), std::string::npos) << e;
  e = errorOf("{\"format\": \"geppetto-competence/1\",\n \"motion\": 3 x}");
  EXPECT_NE(e.find("bad.json: line 2"), std::string::npos) << e;
  // Limits before allocation: nesting and the number of periods.
  e = errorOf(std::string(40, '[') + std::string(40, ']'));
  EXPECT_NE(e.find("max_nesting_depth"), std::string::npos) << e;
  std::string many = R"({"format": "geppetto-competence/1", "motion": "m.bvh", "periods": [)";
  for (int i = 0; i < 1100; ++i) many += std::string(i ? "," : "") + "{\"name\": \"p" + std::to_string(i) + "\", \"start\": " + std::to_string(i) + "}";
  e = errorOf(many + "]}");
  EXPECT_NE(e.find("periods: 1100 periods: more than the limit max_periods = 1024"), std::string::npos) << e;
}

TEST(CompetenceFormat, AFailedLoadOrSaveChangesNothing) {
  const std::string dir = testing::TempDir();
  const std::string path = dir + "/keep.json";
  const Competence good = parseCompetenceText(kMinimal, "min.json");
  saveCompetence(good, path);
  const std::string before = readText(path);
  Competence bad = good;
  bad.periods[1].start = 0;  // out of order
  EXPECT_THROW(saveCompetence(bad, path), Error);
  EXPECT_EQ(readText(path), before);
  EXPECT_THROW(loadCompetence(dir + "/does_not_exist.json"), Error);
}

TEST(CompetenceDesignerApi, EditsValidateAndFailedEditsChangeNothing) {
  CompetenceDesigner d;
  EXPECT_THROW(d.addContactPoint("can", EndEffector::LeftHand, 1.0), Error);  // no motion yet
  d.loadMotion("../drink.bvh", "", repoPath("motions/drink.bvh"));
  EXPECT_NEAR(d.motionLength(), 162.0 / 30.0, 1e-4);
  d.addPeriod("b", 2.0);
  d.addPeriod("a", 0.0);
  ASSERT_EQ(d.competence().periods.size(), 2u);
  EXPECT_EQ(d.competence().periods[0].name, "a");  // kept in time order
  EXPECT_THROW(d.addPeriod("c", 2.0), Error);      // two periods cannot start together
  EXPECT_THROW(d.addPeriod("c", 99.0), Error);     // after the motion
  EXPECT_THROW(d.addPeriod("a", 1.0), Error);      // the name is taken
  d.renamePeriod("b", "drink");
  EXPECT_EQ(d.competence().periods[1].name, "drink");
  // A contact at the place-holder; a point's offset is measured from the motion.
  d.addContact("can", glm::vec3(0.25f, 0.89f, 0.36f));
  d.addContactPoint("can", EndEffector::LeftHand, 1.3);
  const ContactPoint& p = d.competence().contacts[0].points[0];
  // At the grasp the palm is at the can's centre (0.95 m): the offset is 6 cm down to its bottom.
  EXPECT_NEAR(p.offset.y, -0.06f, 0.005f);
  EXPECT_NEAR(glm::length(glm::vec2(p.offset.x, p.offset.z)), 0.0f, 0.005f);
  // Parameters and constraints; a bad one changes nothing.
  d.setParam("a", "look", test::ranged(0.1, 0.5, 0.8), "can");
  const Competence before = d.competence();
  EXPECT_THROW(d.setParam("a", "look", test::ranged(0.6, 0.5, 0.8), "can"), Error);
  EXPECT_THROW(d.setParam("a", "look", test::ranged(0.1, 0.5, 0.8)), Error);          // per contact
  EXPECT_THROW(d.setParam("a", "head_still", test::fixedAt(1), "can"), Error);        // per period
  EXPECT_THROW(d.setParam("zz", "look", test::fixedAt(1), "can"), Error);
  EXPECT_EQ(d.competence(), before);
  d.renameContact("can", "cup");
  EXPECT_DOUBLE_EQ(d.competence().value(0, "look", "cup"), 0.5);
  d.removePeriod("drink");
  d.removeContact("cup");
  EXPECT_TRUE(d.competence().contacts.empty());
  EXPECT_TRUE(d.competence().periods[0].contactParams.empty());
  const std::string path = testing::TempDir() + "/designed.json";
  d.save(path);
  EXPECT_EQ(loadCompetence(path), d.competence());
}

TEST(CompetenceFalloff, ShapesGoFromOneToZeroAtTheRadius) {
  for (Falloff f : {Falloff::Linear, Falloff::Smoothstep, Falloff::Gaussian}) {
    SCOPED_TRACE(falloffName(f));
    EXPECT_DOUBLE_EQ(falloffWeight(f, 0.0, 0.3), 1.0);
    EXPECT_NEAR(falloffWeight(f, 0.3, 0.3), 0.0, 1e-12);
    EXPECT_DOUBLE_EQ(falloffWeight(f, 0.5, 0.3), 0.0);
    double last = 1.0;
    for (double d = 0.01; d < 0.3; d += 0.01) {
      const double w = falloffWeight(f, d, 0.3);
      EXPECT_LT(w, last);
      EXPECT_GT(w, 0.0);
      last = w;
    }
  }
  EXPECT_NEAR(falloffWeight(Falloff::Linear, 0.15, 0.3), 0.5, 1e-12);
  EXPECT_NEAR(falloffWeight(Falloff::Smoothstep, 0.15, 0.3), 0.5, 1e-12);
  EXPECT_GT(falloffWeight(Falloff::Smoothstep, 0.03, 0.3), falloffWeight(Falloff::Linear, 0.03, 0.3));
}

}  // namespace
}  // namespace gp
