// Comm bundles: paths, text setting, and errors that name the path and change nothing.
#include <gtest/gtest.h>

#include "agents/timeline.h"

namespace gp {
namespace {

struct Fixture : ::testing::Test {
  Timeline t{{.length = 100}};
  Comm<double>& lookForward =
      t.root().child("actors").child("anna").child("attention").addConst<double>(
          "look_forward", 0.5, {"probability of looking forward when nothing else asks [0,1]", 0.0, 1.0});
  Comm<glm::vec3>& pos = t.root().child("objects").child("bin").addKeyed<glm::vec3>("position", glm::vec3(2, 0, 6));
  Comm<std::string>& mode = t.root().child("actors").child("anna").addConst<std::string>("mode", "walk");
};

TEST_F(Fixture, PathsReachTheSameComm) {
  EXPECT_EQ(&t.root().get<double>("actors.anna.attention.look_forward"), &lookForward);
  EXPECT_EQ(lookForward.path(), "actors.anna.attention.look_forward");
  EXPECT_EQ(t.root().child("actors").find("anna.attention.look_forward"), &lookForward);
  int n = 0;
  t.root().forEach([&](CommBase&) { ++n; });
  EXPECT_EQ(n, 3);
}

TEST_F(Fixture, SetFromTextForEachKind) {
  t.root().setFromText("actors.anna.attention.look_forward", "0.9", 0);
  EXPECT_EQ(lookForward.get(), 0.9);
  t.root().setFromText("objects.bin.position", "[1, 2, 3]", 40);  // keyed: a key at frame 40
  ASSERT_NE(pos.keys().at(40), nullptr);
  EXPECT_EQ(pos.keys().at(40)->value, glm::vec3(1, 2, 3));
  t.root().setFromText("actors.anna.mode", "run", 0);  // a bare word for a string comm
  EXPECT_EQ(mode.get(), "run");
}

// '*' stands for every child bundle at its place: one --set reaches a parameter of every actor. A
// path that one of them lacks names it and sets none; a '*' with nothing after it, or over a bundle
// without children, is an error.
TEST_F(Fixture, AStarSegmentSetsTheCommInEveryChildBundle) {
  Comm<double>& bobLook = t.root().child("actors").child("bob").child("attention").addConst<double>(
      "look_forward", 0.5, {"probability of looking forward [0,1]", 0.0, 1.0});
  t.root().setFromText("actors.*.attention.look_forward", "0.25", 0);
  EXPECT_EQ(lookForward.get(), 0.25);
  EXPECT_EQ(bobLook.get(), 0.25);
  std::vector<CommBase*> found;
  t.root().collect("actors.*.attention.look_forward", found);
  EXPECT_EQ(found, (std::vector<CommBase*>{&lookForward, &bobLook}));  // in creation order
  found.clear();
  EXPECT_THROW(t.root().collect("*.bin.position", found), Error);  // '*' first: actors has no bin
  // A comm only anna has: bob's absence is named, and anna's value is left alone.
  try {
    t.root().setFromText("actors.*.mode", "run", 0);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("mode"), std::string::npos) << e.what();
  }
  EXPECT_EQ(mode.get(), "walk");
  EXPECT_THROW(t.root().setFromText("actors.*", "1", 0), Error);
  EXPECT_THROW(t.root().setFromText("actors.anna.attention.*.x", "1", 0), Error);  // no child bundles
  EXPECT_THROW(t.root().setFromText("nothing.*.x", "1", 0), Error);
}

TEST_F(Fixture, TypeMismatchNamesThePathAndChangesNothing) {
  t.goTo(99);
  try {
    t.root().setFromText("actors.anna.attention.look_forward", "abc", 0);
    FAIL();
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("actors.anna.attention.look_forward"), std::string::npos) << m;
    EXPECT_NE(m.find("expected a number"), std::string::npos) << m;
  }
  EXPECT_THROW(t.root().setFromText("objects.bin.position", "[1, 2]", 0), Error);
  EXPECT_THROW(t.root().setFromText("objects.bin.position", "\"left\"", 0), Error);
  EXPECT_EQ(lookForward.get(), 0.5);
  EXPECT_EQ(pos.keys().size(), 1u);
  EXPECT_EQ(t.validEnd(), 100);  // the cache is intact
}

TEST_F(Fixture, OutOfRangeIsRejected) {
  try {
    t.root().setFromText("actors.anna.attention.look_forward", "1.5", 0);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("outside the range"), std::string::npos) << e.what();
  }
  EXPECT_EQ(lookForward.get(), 0.5);
}

TEST_F(Fixture, UnknownPathSaysWhatExists) {
  try {
    t.root().setFromText("actors.anna.attention.look_forwrd", "0.1", 0);
    FAIL();
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("actors.anna.attention.look_forwrd"), std::string::npos) << m;
    EXPECT_NE(m.find("look_forward"), std::string::npos) << m;  // the existing names are listed
  }
}

TEST_F(Fixture, WrongTypeLookupAndDuplicatesAreErrors) {
  EXPECT_THROW(t.root().get<int>("actors.anna.attention.look_forward"), Error);
  EXPECT_THROW(t.root().child("objects").child("bin").addConst<double>("position", 1.0), Error);
  EXPECT_THROW(t.root().child("a.b"), Error);
}

}  // namespace
}  // namespace gp
