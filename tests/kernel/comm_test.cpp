// Comms: the three storage kinds, interpolation, the keyed/driven layering, and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/gtc/quaternion.hpp>

#include "agents/timeline.h"

namespace gp {
namespace {

// Writes `value` into a continuous comm, holds/drives a keyed one, as the test asks.
class Writer final : public Agent {
 public:
  Writer(std::string name, std::function<void(const FrameContext&)> fn) : Agent(std::move(name)), fn_(std::move(fn)) {}
  Phase phase() const override { return Phase::Behaviour; }
  void advanceFrame(const FrameContext& c) override { fn_(c); }

 private:
  std::function<void(const FrameContext&)> fn_;
};

TEST(CommConst, OneValueAndEditStalesEverything) {
  Timeline t({.fps = 25, .length = 50});
  auto& c = t.root().addConst<double>("gain", 2.0);
  EXPECT_EQ(c.get(), 2.0);
  t.goTo(30);
  EXPECT_EQ(t.validEnd(), 31);
  c.setConst(2.0);  // unchanged: nothing stale
  EXPECT_EQ(t.validEnd(), 31);
  c.setConst(3.0);
  EXPECT_EQ(t.validEnd(), 0);
  EXPECT_EQ(*c.ptr(), 3.0);
}

TEST(CommKeyed, LinearIsDefaultForNumbersAndHeldOutsideKeys) {
  Timeline t({.fps = 25, .length = 100});
  auto& c = t.root().addKeyed<double>("x");
  c.setKey(10, 1.0);
  c.setKey(20, 3.0);
  t.goTo(5);
  EXPECT_EQ(c.get(), 1.0);
  t.goTo(15);
  EXPECT_DOUBLE_EQ(c.get(), 2.0);
  t.goTo(50);
  EXPECT_EQ(c.get(), 3.0);
}

TEST(CommKeyed, StepAndHermitePerKey) {
  Timeline t({.fps = 25, .length = 100});
  auto& c = t.root().addKeyed<double>("x");
  c.setKey(0, 0.0, Interp::Step);
  c.setKey(10, 10.0, Interp::Hermite);
  c.setKey(20, 10.0);
  c.setKey(30, 0.0);
  t.goTo(9);
  EXPECT_EQ(c.get(), 0.0);  // held until the next key
  t.goTo(10);
  EXPECT_EQ(c.get(), 10.0);
  // Hermite from 10 to 20 with Catmull-Rom tangents: the tangent at 10 is (10-0)/20 = 0.5/frame,
  // at 20 it is (0-10)/20 = -0.5/frame, so the curve bulges above 10 mid-way: 10 + 0.125*10*0.5*2.
  t.goTo(15);
  EXPECT_NEAR(c.get(), 10.0 + 0.125 * 5.0 + 0.125 * 5.0, 1e-9);
}

TEST(CommKeyed, DiscreteTypesAreHeld) {
  Timeline t({.length = 40});
  auto& b = t.root().addKeyed<bool>("flag");
  auto& s = t.root().addKeyed<std::string>("label");
  b.setKey(0, false);
  b.setKey(10, true);
  s.setKey(0, std::string("a"));
  s.setKey(20, std::string("b"));
  t.goTo(9);
  EXPECT_FALSE(b.get());
  EXPECT_EQ(s.get(), "a");
  t.goTo(10);
  EXPECT_TRUE(b.get());
  t.goTo(25);
  EXPECT_EQ(s.get(), "b");
}

TEST(CommKeyed, KeyedCarAtConstantSpeedHasConstantVelocity) {
  Timeline t({.fps = 25, .length = 200});
  auto& pos = t.root().addKeyed<glm::vec3>("car");
  pos.setKey(0, {-20, 0, 10});
  pos.setKey(150, {20, 0, 10});  // 40 m in 6 s
  for (int f : {0, 1, 37, 75, 149}) {
    const glm::vec3 v = pos.keyedRatePerFrame(f) * static_cast<float>(t.fps());
    EXPECT_NEAR(v.x, 40.0 / 6.0, 1e-4) << "frame " << f;
    EXPECT_NEAR(v.z, 0.0, 1e-6);
  }
  EXPECT_EQ(pos.keyedRatePerFrame(150), glm::vec3(0));  // stopped after the last key
}

TEST(CommKeyed, QuaternionsSlerpOnTheShortPath) {
  Timeline t({.length = 20});
  auto& q = t.root().addKeyed<glm::quat>("rot");
  q.setKey(0, glm::angleAxis(glm::radians(0.0f), glm::vec3(0, 1, 0)));
  q.setKey(10, glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 1, 0)));
  t.goTo(5);
  EXPECT_NEAR(glm::degrees(glm::angle(q.get())), 45.0, 1e-3);
}

TEST(CommKeyed, KeyEditStalesFromFirstChangedFrame) {
  Timeline t({.length = 200});
  auto& c = t.root().addKeyed<double>("x");
  c.setKey(0, 0.0);
  c.setKey(100, 1.0);
  c.setKey(150, 1.0);
  t.goTo(199);
  // A key at 120 on the flat 100..150 hold-between-equal-keys? Linear 1..1: value unchanged, but a
  // key at a frame still matters (it releases holders there), so frames from 120 go stale.
  c.setKey(120, 1.0);
  EXPECT_EQ(t.validEnd(), 120);
  t.goTo(199);
  // A changed rate of change stales too (the derived velocity of an object on these keys): it looks
  // ahead along the segment starting at the frame, so it changes a frame before the value does.
  c.setKey(120, 2.0);  // changes the values 101..149, the rate from 100
  EXPECT_EQ(t.validEnd(), 100);
  t.goTo(199);
  c.moveKey(150, 160);  // segment 120..150 becomes 120..160: the rate changes from 120
  EXPECT_EQ(t.validEnd(), 120);
  t.goTo(199);
  c.removeKey(160);  // the value after 120 is then held at 2
  EXPECT_EQ(t.validEnd(), 120);
}

TEST(CommContinuous, CarriesOverAndTransientResets) {
  Timeline t({.length = 10});
  auto& acc = t.root().addContinuous<int>("acc", 0);
  auto& ev = t.root().addContinuous<std::vector<int>>("events", std::vector<int>{});
  ev.setTransient(true);
  t.add<Writer>("w", [&](const FrameContext& c) {
    if (c.frame % 2 == 0) acc.set(acc.get() + 1);
    if (c.frame == 3) ev.set({7});
  });
  t.goTo(3);
  EXPECT_EQ(acc.get(), 2);  // frames 0 and 2
  EXPECT_EQ(ev.get(), std::vector<int>{7});
  t.goTo(4);
  EXPECT_EQ(acc.get(), 3);
  EXPECT_TRUE(ev.get().empty());
  t.goTo(3);  // restored from the cache
  EXPECT_EQ(ev.get(), std::vector<int>{7});
  EXPECT_EQ(acc.get(), 2);
}

TEST(CommLayering, KeysThenHolderThenLeftThenNextKey) {
  Timeline t({.length = 100});
  auto& pos = t.root().addKeyed<glm::vec3>("can");
  pos.setKey(0, {0, 0, 0});
  pos.setKey(80, {5, 0, 0});
  t.add<Writer>("hand", [&](const FrameContext& c) {
    if (c.frame == 10) pos.hold(1);
    if (c.frame >= 10 && c.frame < 30 && pos.heldBy(1)) pos.set({0, 1, float(c.frame)});
    if (c.frame == 30) pos.release();
  });
  t.goTo(9);
  EXPECT_NEAR(pos.get().x, 9 * 5.0f / 80, 1e-5);  // keyed
  t.goTo(20);
  EXPECT_EQ(pos.get(), glm::vec3(0, 1, 20));      // held: the hand's value
  t.goTo(50);
  EXPECT_EQ(pos.get(), glm::vec3(0, 1, 29));      // left where it was put down
  t.goTo(80);
  EXPECT_EQ(pos.get(), glm::vec3(5, 0, 0));       // the next key takes over again
  t.goTo(20);                                     // scrubbing back restores the held state
  EXPECT_TRUE(pos.held());
  EXPECT_EQ(pos.get(), glm::vec3(0, 1, 20));
  // The animator drags the held can at frame 20: the key releases it from that frame.
  pos.setKey(20, {9, 9, 9});
  t.goTo(20);
  EXPECT_FALSE(pos.held());
  EXPECT_EQ(pos.get(), glm::vec3(9, 9, 9));
  t.goTo(25);
  EXPECT_FALSE(pos.heldBy(1));
}

TEST(CommErrors, ReadBeforeAnyValueNamesTheComm) {
  Timeline t({.length = 10});
  auto& c = t.root().child("objects").child("ball").addKeyed<double>("mass");
  try {
    (void)c.get();
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("objects.ball.mass"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("before any value"), std::string::npos) << e.what();
  }
}

TEST(CommErrors, KeyOutsideTheSceneIsRejectedAndChangesNothing) {
  Timeline t({.length = 10});
  auto& c = t.root().addKeyed<double>("x", 1.0);
  t.goTo(9);
  EXPECT_THROW(c.setKey(-1, 5.0), Error);
  EXPECT_THROW(c.setKey(10, 5.0), Error);
  try {
    c.setKey(-3, 5.0);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'x'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("negative frame -3"), std::string::npos);
  }
  EXPECT_EQ(c.keys().size(), 1u);
  EXPECT_EQ(t.validEnd(), 10);  // nothing stale
}

TEST(CommErrors, NoNaNReachesAComm) {
  Timeline t({.length = 10});
  auto& k = t.root().addKeyed<glm::vec3>("p", glm::vec3(0));
  auto& c = t.root().addContinuous<double>("v", 0.0);
  EXPECT_THROW(k.setKey(3, glm::vec3(0, NAN, 0)), Error);
  EXPECT_THROW(c.setInitial(INFINITY), Error);
  t.add<Writer>("bad", [&](const FrameContext& f) {
    if (f.frame == 5) c.set(std::sqrt(-1.0));
  });
  t.goTo(4);
  EXPECT_THROW(t.goTo(6), Error);
  // The failed frame left nothing half-computed behind; earlier frames are still cached.
  EXPECT_EQ(t.validEnd(), 5);
  t.resetStats();
  t.goTo(4);
  EXPECT_EQ(t.stats().advanceCalls, 0u);
  EXPECT_TRUE(std::isfinite(c.get()));
}

// A transient list (a frame's events): appends build this frame's list, each is delivered, the list
// starts empty again next frame, restoring a frame restores its list, and a NaN element is refused.
TEST(CommContinuous, AppendBuildsThisFramesListAndRefusesNaN) {
  Timeline t({.length = 10});
  auto& list = t.root().addContinuous<std::vector<double>>("events", std::vector<double>{});
  list.setTransient(true);
  auto& seen = t.root().addContinuous<int>("seen", 0);
  t.add<Writer>("w", [&](const FrameContext& f) {
    for (int i = 0; i <= f.frame % 3; ++i) list.append(10.0 * f.frame + i);
    if (f.frame == 8) list.append(std::nan(""));
  });
  struct Counter final : public Agent {
    Counter(Comm<std::vector<double>>& l, Comm<int>& s) : Agent("counter"), l_(l), s_(s) { l.subscribe(*this); }
    Phase phase() const override { return Phase::Behaviour; }
    void advanceFrame(const FrameContext&) override {}
    void paramChanged(CommBase&) override { s_.set(static_cast<int>(l_.ptr()->size())); }
    Comm<std::vector<double>>& l_;
    Comm<int>& s_;
  };
  t.add<Counter>(list, seen);
  t.goTo(5);
  EXPECT_EQ(*list.ptr(), (std::vector<double>{50, 51, 52}));
  EXPECT_EQ(seen.get(), 3);  // every append was delivered
  t.goTo(6);
  EXPECT_EQ(*list.ptr(), (std::vector<double>{60}));  // a new frame starts from the empty list
  t.goTo(4);
  EXPECT_EQ(*list.ptr(), (std::vector<double>{40, 41}));  // restored from the cache
  EXPECT_THROW(t.goTo(8), Error);
}

TEST(CommErrors, FrameBeyondTheSceneIsAnErrorAndKeepsTheCache) {
  Timeline t({.length = 10});
  t.root().addContinuous<int>("x", 0);
  t.add<Writer>("w", [](const FrameContext&) {});
  t.goTo(9);
  try {
    t.goTo(10);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("frame 10 is outside"), std::string::npos);
  }
  EXPECT_THROW(t.goTo(-1), Error);
  EXPECT_EQ(t.validEnd(), 10);
  EXPECT_EQ(t.frame(), 9);
}

}  // namespace
}  // namespace gp

namespace gp {
namespace {
// A struct with padding must not carry indeterminate padding into the state blobs.
struct Padded {
  uint8_t a = 0;
  double b = 0;
  bool operator==(const Padded&) const = default;
  void save(StateWriter& w) const {
    w.pod(a);
    w.pod(b);
  }
  void load(StateReader& r) {
    r.pod(a);
    r.pod(b);
  }
};
TEST(CommState, TypesWithTheirOwnSaveAreWrittenFieldByField) {
  std::vector<Padded> v(2);
  std::memset(static_cast<void*>(v.data()), 0xab, sizeof(Padded) * 2);  // garbage in the padding
  v[0].a = 1;
  v[0].b = 2;
  v[1].a = 3;
  v[1].b = 4;
  std::vector<uint8_t> blob;
  StateWriter w(blob);
  saveValue(w, v);
  w.finish();
  EXPECT_EQ(blob.size(), 4u + 2 * 9u);  // count + two (1 + 8) records: no padding written
  for (uint8_t byte : blob) EXPECT_NE(byte, 0xab);
  std::vector<Padded> back;
  StateReader r(blob.data(), blob.size());
  loadValue(r, back);
  EXPECT_EQ(back, (std::vector<Padded>{{1, 2}, {3, 4}}));
}
TEST(CommState, AWriterAppendsAfterWhatTheBlobHeldAndTrimsWhenFinished) {
  // The writer grows the blob ahead of its writes in large steps: the bytes must still come out
  // in order after the blob's old contents, across several steps, with nothing after them.
  std::vector<uint8_t> blob = {7, 8, 9};
  {
    StateWriter w(blob);
    for (uint32_t i = 0; i < 50'000; ++i) w.pod<uint32_t>(i * 2654435761u);
    const uint8_t tail[5] = {1, 2, 3, 4, 5};
    w.raw(tail, 5);
    EXPECT_EQ(w.size(), 3u + 50'000u * 4u + 5u);
  }
  ASSERT_EQ(blob.size(), 3u + 50'000u * 4u + 5u);
  StateReader r(blob.data(), blob.size());
  EXPECT_EQ(r.pod<uint8_t>(), 7);
  EXPECT_EQ(r.pod<uint8_t>(), 8);
  EXPECT_EQ(r.pod<uint8_t>(), 9);
  for (uint32_t i = 0; i < 50'000; ++i) ASSERT_EQ(r.pod<uint32_t>(), i * 2654435761u) << i;
  for (uint8_t k = 1; k <= 5; ++k) EXPECT_EQ(r.pod<uint8_t>(), k);
  EXPECT_TRUE(r.atEnd());
}

}  // namespace
}  // namespace gp
