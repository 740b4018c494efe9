// The colonnade of Figures 4.11 and 4.13 (assets/scenes/columns_*.json), 60 s each, through the
// dump: the look-forward preset spends >= 60% of the time on undirected_forward looks and the
// look-around preset <= 30%; their mean gaze pitch differs by >= 10 degrees; in the look-around
// preset the gold column gets at least twice the looks of any other column.
#include <gtest/gtest.h>

#include "attention_test_util.h"

namespace gp {
namespace {
using namespace attention_test;

struct Summary {
  double forwardShare = 0, meanPitch = 0;
  std::map<std::string, int> looks;  // object looks per object id
};

Summary run(const char* file) {
  Simulation sim(loadScene(std::string(GEPPETTO_SOURCE_DIR) + "/assets/scenes/" + file));
  Actor& walker = *sim.findActor("walker");
  const int frames = sim.timeline().length();
  EXPECT_EQ(frames, 60 * 25);
  Summary s;
  int forward = 0, lastCount = -1;
  double pitch = 0;
  for (int f = 0; f < frames; ++f) {
    sim.timeline().goTo(f);
    const auto rec = sim.frameRecord()["actors"]["walker"];
    if (rec.value("look_source", "") == "undirected_forward") ++forward;
    pitch += gazePitch(walker);
    const int c = gazeValue<int>(walker, "look_count");
    if (c != lastCount && rec.contains("focus") && rec["focus"].is_object() && rec["focus"].contains("object"))
      ++s.looks[rec["focus"]["object"].get<std::string>()];
    lastCount = c;
  }
  s.forwardShare = static_cast<double>(forward) / frames;
  s.meanPitch = pitch / frames;
  return s;
}

TEST(AttentionColumns, PresetsOfFigures411And413) {
  const Summary fwd = run("columns_look_forward.json");
  const Summary around = run("columns_look_around.json");
  EXPECT_GE(fwd.forwardShare, 0.6);
  EXPECT_LE(around.forwardShare, 0.3);
  EXPECT_GE(std::abs(fwd.meanPitch - around.meanPitch), 10.0) << fwd.meanPitch << " " << around.meanPitch;
  const int gold = around.looks.count("gold_column") ? around.looks.at("gold_column") : 0;
  int other = 0;
  for (const auto& [id, n] : around.looks)
    if (id != "gold_column") other = std::max(other, n);
  EXPECT_GE(gold, 2 * other) << "gold " << gold << ", busiest other column " << other;
  EXPECT_GE(gold, 3);
  std::printf("forward share %.3f / %.3f, mean pitch %.1f / %.1f deg, gold looks %d, busiest other %d\n", fwd.forwardShare,
              around.forwardShare, fwd.meanPitch, around.meanPitch, gold, other);
}

}  // namespace
}  // namespace gp
