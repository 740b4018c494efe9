// The colonnade of Figures 4.11 and 4.13 (assets/scenes/columns_*.json), 60 s each, through the
// dump: the look-forward preset spends >= 60% of the time on undirected_forward looks and the
// look-around preset <= 30%; their mean gaze pitch differs by >= 10 degrees; in the look-around
// preset the gold column gets at least twice the undirected looks of any other column (pooled over
// four seeds). The walker strolls (speed modifier 0.45) 9 m into the colonnade, so the gold column
// stays ahead of it, in the aware list, for the whole minute.
#include <gtest/gtest.h>

#include "attention_test_util.h"

namespace gp {
namespace {
using namespace attention_test;

struct Summary {
  double forwardShare = 0, meanPitch = 0;
  std::map<std::string, int> looks;  // undirected object looks per object id
  std::map<std::string, int> sources;  // looks per look_source
};

Summary run(const char* file, uint64_t seed = 0) {
  SimulationOptions opts;
  if (seed) opts.seed = seed;
  Simulation sim(loadScene(std::string(GEPPETTO_SOURCE_DIR) + "/assets/scenes/" + file), opts);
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
    // Undirected looks at objects (the walking agents' own monitor requests for columns near the
    // path are a different source, 6.4.3, and say nothing about interest).
    if (c != lastCount && rec.value("look_source", "") == "undirected_object" && rec.contains("focus") && rec["focus"].is_object() &&
        rec["focus"].contains("object"))
      ++s.looks[rec["focus"]["object"].get<std::string>()];
    if (c != lastCount) ++s.sources[rec.value("look_source", "none")];
    lastCount = c;
  }
  s.forwardShare = static_cast<double>(forward) / frames;
  s.meanPitch = pitch / frames;
  return s;
}

TEST(AttentionColumns, PresetsOfFigures411And413) {
  const Summary fwd = run("columns_look_forward.json");
  const Summary around = run("columns_look_around.json");
  // The gold column's share of undirected object looks, over four seeds (one 60 s walk gives only
  // about two dozen such looks: too few for a ratio).
  Summary pooled = around;
  for (uint64_t seed : {2, 3, 4})
    for (const auto& [id, n] : run("columns_look_around.json", seed).looks) pooled.looks[id] += n;
  EXPECT_GE(fwd.forwardShare, 0.6);
  EXPECT_LE(around.forwardShare, 0.3);
  EXPECT_GE(std::abs(fwd.meanPitch - around.meanPitch), 10.0) << fwd.meanPitch << " " << around.meanPitch;
  const int gold = pooled.looks.count("gold_column") ? pooled.looks.at("gold_column") : 0;
  int other = 0;
  for (const auto& [id, n] : pooled.looks)
    if (id != "gold_column") other = std::max(other, n);
  EXPECT_GE(gold, 2 * other) << "gold " << gold << ", busiest other column " << other;
  EXPECT_GE(gold, 3);
  for (const auto& [k, n] : around.sources) std::printf("look-around looks from %s: %d\n", k.c_str(), n);
  std::printf("forward share %.3f / %.3f, mean pitch %.1f / %.1f deg, gold looks %d, busiest other %d\n", fwd.forwardShare,
              around.forwardShare, fwd.meanPitch, around.meanPitch, gold, other);
}

}  // namespace
}  // namespace gp
