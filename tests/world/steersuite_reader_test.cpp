// SteerSuite test-case reader: every public file loads with the counts SteerSuite's own reader
// gives (shared/steersuite/README.md §7), and bad files fail with the file, the line and why.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "comms/error.h"
#include "steersuite_common.h"
#include "world/steersuite/steersuite_random.h"
#include "world/steersuite/steersuite_reader.h"

using namespace gp::steersuite;

namespace {

struct Expected {
  const char* file;
  size_t agents;
  size_t obstacles;
  size_t emitters;
};

// Agent and obstacle counts after expansion, from the README's table of public files.
const Expected kPublic[] = {
    {"3-squeeze.xml", 3, 2, 0},
    {"3-way-confusion-2.xml", 3, 0, 0},
    {"4-way-confusion.xml", 4, 0, 0},
    {"4-way-oncomming-square-obstacle.xml", 400, 5, 0},
    {"4-way-oncomming.xml", 80, 4, 0},
    {"almost-Vortex.xml", 12, 1, 0},
    {"basic-office.xml", 400, 20, 0},
    {"bottleneck-evacuation.xml", 200, 5, 0},
    {"bottleneck-squeeze-2.xml", 1000, 2, 0},
    {"circle-20.xml", 20, 0, 0},
    {"concentric-circles.xml", 20, 0, 0},
    {"concentric-circles_500.xml", 500, 0, 0},
    {"crossing-1.xml", 2, 0, 0},
    {"crossing-3.xml", 2, 0, 0},
    {"crossing-5.xml", 2, 0, 0},
    {"crossing-obstacle.xml", 2, 1, 0},
    {"curves.xml", 1, 6, 0},
    {"cut-across-2.xml", 6, 0, 0},
    {"doorway-two-way.xml", 2, 4, 0},
    {"fan-in.xml", 6, 0, 0},
    {"forest.xml", 500, 700, 0},
    {"free-tickets2.xml", 100, 0, 0},
    {"fun.xml", 3, 2, 0},
    {"hallway-four-way-2.xml", 400, 4, 0},
    {"hallway-four-way-open.xml", 400, 0, 0},
    {"hallway-one-way.xml", 200, 2, 0},
    {"hallway-twoway-2.xml", 800, 2, 0},
    {"not-so-simple-examplev2.xml", 120, 2, 0},
    {"oncoming-1.xml", 2, 0, 0},
    {"oncoming-3.xml", 2, 0, 0},
    {"oncoming-group-ref-alone.xml", 2, 0, 0},
    {"oncoming-obstacle.xml", 2, 1, 0},
    {"overtake-obstacle.xml", 2, 3, 0},
    {"plain-obstructed.xml", 2, 0, 0},
    {"random.xml", 4000, 4, 0},
    {"similar-direction.xml", 2, 0, 0},
    {"simple-2.xml", 1, 0, 0},
    {"simple-emitter.xml", 0, 2, 1},
    {"simple-obstacle-1.xml", 1, 1, 0},
    {"simple-obstacle-example.xml", 1, 2, 0},
    {"simple_examplev2.xml", 1, 2, 0},
    {"surprise-1.xml", 2, 1, 0},
    {"testing.xml", 3, 0, 0},
    {"wall-squeeze.xml", 3, 3, 0},
    {"more/4-way-confusion.xml", 4, 0, 0},
    {"more/circle-10.xml", 10, 0, 0},
    {"more/circle-15.xml", 15, 0, 0},
    {"more/circle-20.xml", 20, 0, 0},
    {"more/circle-obstacle-10.xml", 10, 1, 0},
    {"more/circle-obstacle-15.xml", 15, 1, 0},
    {"more/circle-obstacle-20.xml", 20, 1, 0},
    {"more/oncoming-1.xml", 2, 0, 0},
    {"more/testcase-0.xml", 20, 0, 0},
};

std::string readError(const std::string& xml) {
  try {
    parseTestCase(xml, "case.xml");
  } catch (const gp::Error& e) {
    return e.what();
  }
  return "";
}

const char* kHeader =
    "<SteerBenchTestCase xmlns=\"http://www.magix.ucla.edu/steerbench\">\n"
    "<header><version>1.0</version><name>t</name>\n"
    "<worldBounds><xmin>-10</xmin><xmax>10</xmax><ymin>0</ymin><ymax>0</ymax><zmin>-10</zmin><zmax>10</zmax></worldBounds>\n"
    "</header>\n";

std::string agentXml(const std::string& extraInit = "", const std::string& goalExtra = "") {
  return "<agent><name>a</name><initialConditions><radius>0.5</radius><speed>0</speed>"
         "<position><x>1</x><y>0</y><z>2</z></position><direction><x>1</x><y>0</y><z>0</z></direction>" +
         extraInit +
         "</initialConditions><goalSequence><seekStaticTarget><targetLocation><x>5</x><y>0</y><z>2</z></targetLocation>"
         "<desiredSpeed>1.3</desiredSpeed>" +
         goalExtra + "</seekStaticTarget></goalSequence></agent>\n";
}

}  // namespace

TEST(SteersuiteReader, EveryPublicCaseLoadsWithTheReadmeCounts) {
  ASSERT_TRUE(std::filesystem::is_directory(gp_test::steersuiteDir())) << gp_test::steersuiteDir();
  // Every .xml file in the folders is in the table (so a new or renamed file is noticed).
  std::set<std::string> listed;
  for (const Expected& e : kPublic) listed.insert(e.file);
  size_t found = 0;
  for (const char* sub : {"", "more"})
    for (const auto& entry : std::filesystem::directory_iterator(gp_test::steersuiteDir() / sub)) {
      if (entry.path().extension() != ".xml") continue;
      ++found;
      const std::string rel = std::string(sub).empty() ? entry.path().filename().string() : std::string(sub) + "/" + entry.path().filename().string();
      EXPECT_TRUE(listed.count(rel)) << rel << " is not in the README's table";
    }
  EXPECT_EQ(found, 53u);
  for (const Expected& e : kPublic) {
    SCOPED_TRACE(e.file);
    const TestCase tc = readTestCase(gp_test::steersuiteCase(e.file));
    const ExpandedCase x = expandTestCase(tc);
    EXPECT_EQ(x.agents.size(), e.agents);
    EXPECT_EQ(x.obstacles.size(), e.obstacles);
    EXPECT_EQ(x.emitters.size(), e.emitters);
    for (const Agent& a : x.agents) {
      EXPECT_FLOAT_EQ(a.radius, 0.5f);
      EXPECT_FALSE(a.goals.empty());
    }
  }
}

TEST(SteersuiteReader, HeaderFieldsAndElementDetails) {
  const TestCase c = readTestCase(gp_test::steersuiteCase("concentric-circles.xml"));  // misplaced declaration
  EXPECT_EQ(c.name, "concentric circles");
  EXPECT_EQ(c.version, "1.0");
  EXPECT_FLOAT_EQ(c.worldBounds.xmin, -50);
  EXPECT_FLOAT_EQ(c.agents.at(0).goals.at(0).desiredSpeed, 1.25f);

  const TestCase v = readTestCase(gp_test::steersuiteCase("simple_examplev2.xml"));
  EXPECT_EQ(v.version, "1.2");
  ASSERT_EQ(v.agents.size(), 1u);
  EXPECT_EQ(v.agents[0].goals.size(), 6u);
  EXPECT_FALSE(v.agents[0].goals[0].steeringAlgorithm.empty());  // Behaviour block read, name trimmed
  EXPECT_EQ(v.agents[0].goals[0].steeringAlgorithm.find_first_of(" \n\t"), std::string::npos);

  const TestCase h = readTestCase(gp_test::steersuiteCase("hallway-twoway-2.xml"));
  ASSERT_FALSE(h.agents.empty());
  EXPECT_EQ(h.agents[0].goals[0].type, Goal::SeekAxisAlignedBoxRegion);
  EXPECT_TRUE(h.agents[0].goals[0].hasGoalRegion);

  const TestCase f = readTestCase(gp_test::steersuiteCase("forest.xml"));
  EXPECT_EQ(f.cameras.size(), 3u);
  EXPECT_FLOAT_EQ(f.cameras[0].position.y, 150);
  ASSERT_EQ(f.agents.size(), 1u);
  EXPECT_EQ(f.agents[0].goals.size(), 3u);
  for (const Goal& g : f.agents[0].goals) EXPECT_TRUE(g.targetIsRandom);

  const TestCase circle = readTestCase(gp_test::steersuiteCase("circle-20.xml"));  // extra goal children ignored
  EXPECT_GT(circle.worldBounds.xmin, circle.worldBounds.xmax);                     // inverted, kept as written
}

TEST(SteersuiteReader, MisplacedDeclarationCommentsAndNamespacesAreHandled) {
  const std::string xml = "<!-- licence -->\n<?xml version=\"1.0\"?>\n<ss:SteerBenchTestCase xmlns:ss=\"x\">"
                          "<ss:header><ss:version> 1.0 </ss:version><ss:name>\n  n  \n</ss:name>"
                          "<ss:worldBounds><ss:xmin>-1</ss:xmin><ss:xmax>1</ss:xmax><ss:ymin>0</ss:ymin><ss:ymax>0</ss:ymax>"
                          "<ss:zmin>-1</ss:zmin><ss:zmax>1</ss:zmax></ss:worldBounds></ss:header>"
                          "<!-- <agent>commented out</agent> --></ss:SteerBenchTestCase>";
  const TestCase tc = parseTestCase(xml, "ns.xml");
  EXPECT_EQ(tc.name, "n");
  EXPECT_TRUE(tc.agents.empty());
}

TEST(SteersuiteReader, RandomFlagFollowsTheReadersRules) {
  // An explicit triple after <random>true</random> clears the flag; a goal-level false never does.
  std::string a = std::string(kHeader) +
                  "<agent><initialConditions><radius>0.5</radius><speed>0</speed><position><x>0</x><y>0</y><z>0</z></position>"
                  "<direction><random>true</random></direction></initialConditions><goalSequence>"
                  "<seekStaticTarget><random>true</random><targetLocation><x>1</x><y>0</y><z>0</z></targetLocation><desiredSpeed>1</desiredSpeed></seekStaticTarget>"
                  "<seekStaticTarget><targetLocation><random>true</random></targetLocation><random>false</random><desiredSpeed>1</desiredSpeed></seekStaticTarget>"
                  "<seekStaticTarget><targetLocation><x>1</x><y>0</y><z>0</z></targetLocation><random>true</random><desiredSpeed>1</desiredSpeed><state>x</state></seekStaticTarget>"
                  "</goalSequence></agent></SteerBenchTestCase>";
  const TestCase tc = parseTestCase(a, "r.xml");
  ASSERT_EQ(tc.agents.at(0).goals.size(), 3u);
  EXPECT_FALSE(tc.agents[0].goals[0].targetIsRandom);
  EXPECT_TRUE(tc.agents[0].goals[1].targetIsRandom);
  EXPECT_TRUE(tc.agents[0].goals[2].targetIsRandom);
  EXPECT_TRUE(tc.agents[0].init.directionRandom);
}

TEST(SteersuiteReader, BadFilesNameTheFileLineAndReason) {
  // Malformed XML.
  EXPECT_EQ(readError(std::string(kHeader) + "<agent>\n</agnt></SteerBenchTestCase>").rfind("case.xml:6: </agnt> closes <agent>", 0), 0u)
      << readError(std::string(kHeader) + "<agent>\n</agnt></SteerBenchTestCase>");
  EXPECT_NE(readError("<SteerBenchTestCase>\n<!-- never closed").find("case.xml:2: unterminated comment"), std::string::npos);
  EXPECT_NE(readError(std::string(kHeader) + "\n").find("is not closed"), std::string::npos);
  // Wrong root, header not first.
  EXPECT_NE(readError("<Other/>").find("case.xml:1: root element is <Other>"), std::string::npos);
  EXPECT_NE(readError("<SteerBenchTestCase><agent/></SteerBenchTestCase>").find("<header> must be the first child"), std::string::npos);
  // Strictness: unknown elements at the top level, in header, agent, bounds, triples, obstacles...
  EXPECT_NE(readError(std::string(kHeader) + "<wall/>\n</SteerBenchTestCase>").find("case.xml:5: unknown element <wall>"), std::string::npos);
  EXPECT_NE(readError(std::string(kHeader) + "<obstacle><xmin>0</xmin><xmax>1</xmax><ymin>0</ymin><ymax>1</ymax><zmin>0</zmin><zmax>1</zmax><w>1</w></obstacle></SteerBenchTestCase>")
                .find("unknown element <w> inside <obstacle>"),
            std::string::npos);
  EXPECT_NE(readError(std::string(kHeader) + "<obstacle><xmin>0</xmin><xmax>1</xmax><ymin>0</ymin><ymax>1</ymax><zmin>0</zmin></obstacle></SteerBenchTestCase>")
                .find("<obstacle> lacks <zmax>"),
            std::string::npos);
  // ... but unknown children of initialConditions and of a goal are ignored.
  EXPECT_EQ(readError(std::string(kHeader) + agentXml("<mood>calm</mood>", "<state>x</state><flowType>y</flowType>") + "</SteerBenchTestCase>"), "");
  // Triples: both forms, or neither, is an error; random must be true/false.
  EXPECT_NE(readError(std::string(kHeader) + agentXml().replace(agentXml().find("<x>1</x>"), 8, "<random>true</random><x>1</x>") + "</SteerBenchTestCase>")
                .find("gives both x/y/z and <random>"),
            std::string::npos);
  EXPECT_NE(readError(std::string(kHeader) + agentXml("", "<random>yes</random>") + "</SteerBenchTestCase>").find("'yes' is neither 'true' nor 'false'"),
            std::string::npos);
  // Missing values SteerSuite leaves undefined; bad numbers; bad version.
  std::string noRadius = agentXml();
  noRadius.erase(noRadius.find("<radius>0.5</radius>"), 20);
  EXPECT_NE(readError(std::string(kHeader) + noRadius + "</SteerBenchTestCase>").find("case.xml:5: <initialConditions> lacks <radius>"), std::string::npos);
  std::string badNumber = agentXml();
  badNumber.replace(badNumber.find("1.3"), 3, "fast");
  EXPECT_NE(readError(std::string(kHeader) + badNumber + "</SteerBenchTestCase>").find("'fast' is not a number"), std::string::npos);
  std::string v2 = kHeader;
  v2.replace(v2.find("1.0"), 3, "2.0");
  EXPECT_NE(readError(v2 + "</SteerBenchTestCase>").find("case.xml:2: version '2.0' is not one of"), std::string::npos);
  // A file that does not exist.
  EXPECT_THROW(readTestCase("/nonexistent/case.xml"), gp::Error);
}
