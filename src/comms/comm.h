#pragma once
// Comm<T>: one typed value shared by any number of agents (thesis A.1). Agents may cache ptr():
// reading the current value is then one pointer dereference. Three storage kinds:
//   Const       one value for the whole animation; changing it makes the whole animation stale.
//   Keyed       only the animator's keys are stored; the value at a frame comes from the keys.
//   Continuous  a value for every computed frame, written by agents (kept in the frame cache).
//
// Layering of a Keyed comm that agents may also drive (an object's position: keyed, ballistic, or
// carried in a hand). At each frame the published value is, in order of precedence:
//   1. a key exactly at this frame: the key wins and releases any holder (so an animator dragging a
//      held object takes it back from that frame on);
//   2. while an agent holds the comm (hold()): the agent's last written value;
//   3. after an agent let go (release()) and until the next key: the value it was left at;
//   4. otherwise the interpolated keys.
// The mode (keyed/held/left) and the value are part of the per-frame state, so scrubbing restores
// them exactly. While a keyed comm follows its keys its state is implied by the keys and the frame,
// so the frame's state records only the keyed comms that are held or left (the timeline keeps that
// list); a comm with at most one key that follows it is "still": its value is the same at every
// frame, and the timeline neither re-evaluates nor saves it. A scene of 10,000 props then costs
// nothing per frame for the props that do not move.
#include <cassert>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <typeinfo>
#include <vector>

#include "comms/error.h"
#include "comms/keyframes.h"
#include "comms/state_io.h"
#include "comms/value_traits.h"

namespace gp {

class Agent;
class CommBase;

enum class CommKind : uint8_t { Const, Keyed, Continuous };

// What a comm needs from the timeline that owns it (implemented by Timeline).
class CommHost {
 public:
  virtual ~CommHost() = default;
  virtual bool computing() const = 0;       // inside the computation of a frame
  virtual int currentFrame() const = 0;     // the frame being computed or shown
  virtual int length() const = 0;           // frames in the scene
  virtual void invalidateFrom(int frame) = 0;
  virtual void deliver(Agent& agent, CommBase& comm) = 0;  // param-changed trigger
  virtual void registerComm(CommBase& c) = 0;
  virtual void unregisterComm(CommBase& c) = 0;
  // A keyed comm leaves its keys (hold() while following them): its state is now per frame.
  virtual void keyedOffKeys(CommBase&) {}
  // A keyed comm's key count crossed between "at most one" and "two or more" (still vs varying).
  virtual void keyedShapeChanged() {}
};

// Documentation and limits of a comm, given where it is declared (unit and range; sliders use it).
struct CommInfo {
  std::string doc;   // what it means, with its unit
  double min = -std::numeric_limits<double>::infinity();  // inclusive, for numbers
  double max = std::numeric_limits<double>::infinity();
};

class CommBase {
 public:
  CommBase(CommHost& host, std::string path, CommKind kind, CommInfo info)
      : host_(&host), path_(std::move(path)), kind_(kind), info_(std::move(info)) {}
  virtual ~CommBase() = default;
  CommBase(const CommBase&) = delete;
  CommBase& operator=(const CommBase&) = delete;

  const std::string& path() const { return path_; }
  CommKind kind() const { return kind_; }
  const CommInfo& info() const { return info_; }
  bool hasValue() const { return has_; }
  virtual const std::type_info& type() const = 0;
  virtual const char* typeText() const = 0;

  // An agent asks to be told (paramChanged) whenever this comm's value is written or changes.
  void subscribe(Agent& a) { dependents_.push_back(&a); }
  void unsubscribe(Agent& a);

  // Text and JSON access, used by scene files, --set and the GUI. For a Const comm this sets the
  // value; for a Keyed comm it sets a key at `frame`; for a Continuous comm, its initial value.
  // Throws gp::Error naming the path on a type mismatch or a value out of range; changes nothing then.
  virtual void setFromJson(const nlohmann::json& j, int frame) = 0;
  void setFromText(const std::string& text, int frame);
  virtual nlohmann::json toJson() const = 0;

  // --- used by the timeline ---
  virtual bool stateful() const = 0;     // has per-frame state in the cache
  virtual bool needsBeginFrame() const = 0;
  virtual void beginFrame(int frame) = 0;
  virtual void resetToStart() = 0;       // before frame 0
  virtual void saveState(StateWriter& w) const = 0;
  virtual void loadState(StateReader& r, int frame) = 0;
  // Keyed comms only (no-ops otherwise): the value changes from frame to frame while following the
  // keys (two or more keys); back to following the keys at `frame`; re-evaluate at `frame` if
  // following them.
  virtual bool keyedVarying() const { return false; }
  virtual bool keyedFollowing() const { return true; }
  virtual void restoreKeyed(int) {}
  virtual void refreshKeyed(int) {}
  void detachHost() { host_ = nullptr; }

  // Free for whoever declared the comm (the world stores the owning object's index, to map the
  // timeline's list of held comms back to objects without a lookup).
  uint32_t ownerTag = UINT32_MAX;

 protected:
  void notify() {
    for (Agent* a : dependents_) host_->deliver(*a, *this);
  }
  [[noreturn]] void fail(const std::string& why) const { throw Error("comm '" + path_ + "': " + why); }

  CommHost* host_;
  std::string path_;
  CommKind kind_;
  CommInfo info_;
  bool has_ = false;
  std::vector<Agent*> dependents_;

 private:
  friend class Timeline;
  uint32_t keyedIndex_ = UINT32_MAX;  // position among the timeline's keyed comms
  bool offKeysListed_ = false;        // in the timeline's list of held/left keyed comms
};

template <class T>
class Comm final : public CommBase {
 public:
  Comm(CommHost& host, std::string path, CommKind kind, CommInfo info = {})
      : CommBase(host, std::move(path), kind, std::move(info)) {}

  // The current value, checked: throws if the comm has no value yet.
  const T& get() const {
    if (!has_) fail("read before any value was set");
    return value_;
  }
  // Unchecked fast path. The pointer stays valid for the comm's life.
  const T* ptr() const { return &value_; }
  const std::type_info& type() const override { return typeid(T); }
  const char* typeText() const override { return typeDescription<T>(); }

  // ---- Edits (the animator, scene files, the GUI). Never called while a frame is computed. ----

  // Const: set the one value. Makes the whole animation stale if it changed.
  void setConst(const T& v) {
    assert(kind_ == CommKind::Const && "setConst on a non-const comm");
    checkEdit(v);
    const bool changed = !has_ || !equalValue(v, value_);
    value_ = v;
    has_ = true;
    if (changed) host_->invalidateFrom(0);
  }
  // Continuous: the value before frame 0.
  void setInitial(const T& v) {
    assert(kind_ == CommKind::Continuous && "setInitial on a non-continuous comm");
    checkEdit(v);
    const bool changed = !hasInitial_ || !equalValue(v, initial_);
    initial_ = v;
    hasInitial_ = true;
    if (changed) host_->invalidateFrom(0);
  }
  // Keyed: add or replace a key. Stales frames from the first one whose value changed.
  void setKey(int frame, const T& v, std::optional<Interp> interp = std::nullopt) {
    assert(kind_ == CommKind::Keyed && "setKey on a non-keyed comm");
    checkFrame(frame);
    checkEdit(v);
    Keyframes<T> old = keys_;
    keys_.set(frame, v, interp.value_or(defaultInterp()));
    staleAfterKeyEdit(old, frame, frame);
    afterKeyEdit(old);
  }
  // Keyed: remove the key at `frame` (an error if there is none).
  void removeKey(int frame) {
    assert(kind_ == CommKind::Keyed);
    Keyframes<T> old = keys_;
    if (!keys_.remove(frame)) fail("no key at frame " + std::to_string(frame) + " to remove");
    staleAfterKeyEdit(old, frame, frame);
    afterKeyEdit(old);
  }
  // Keyed: move the key at `from` to `to` (replacing any key there).
  void moveKey(int from, int to) {
    assert(kind_ == CommKind::Keyed);
    checkFrame(to);
    const Key<T>* k = keys_.at(from);
    if (!k) fail("no key at frame " + std::to_string(from) + " to move");
    Keyframes<T> old = keys_;
    const Key<T> copy = *k;
    keys_.remove(from);
    keys_.set(to, copy.value, copy.interp);
    staleAfterKeyEdit(old, std::min(from, to), std::max(from, to));
    afterKeyEdit(old);
  }
  const Keyframes<T>& keys() const { return keys_; }
  // The keyed value (layer 4) at a possibly fractional frame, and its rate of change per second.
  std::optional<T> keyedAt(double frame) const {
    if (keys_.empty()) return std::nullopt;
    return keys_.eval(frame);
  }
  T keyedRatePerFrame(double frame) const { return keys_.empty() ? T{} : keys_.ratePerFrame(frame); }

  void setFromJson(const nlohmann::json& j, int frame) override {
    T v{};
    if (!fromJsonValue(j, v)) fail(std::string("expected ") + typeDescription<T>() + ", got " + j.dump());
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      const double d = static_cast<double>(v);
      if (d < info_.min || d > info_.max)
        fail(j.dump() + " is outside the range [" + num(info_.min) + ", " + num(info_.max) + "]");
    }
    switch (kind_) {
      case CommKind::Const: setConst(v); break;
      case CommKind::Keyed: setKey(frame, v); break;
      case CommKind::Continuous: setInitial(v); break;
    }
  }
  nlohmann::json toJson() const override { return has_ ? toJsonValue(value_) : nlohmann::json(); }

  // ---- Writes by agents while a frame is computed. ----

  // Continuous: write this frame's value. Keyed: write the driven value (the caller must hold it).
  // Every write is delivered to the dependents, in order, even if the value did not change.
  void set(const T& v) {
    assert(host_->computing() && "agents write comms only while a frame is computed");
    assert((kind_ == CommKind::Continuous || mode_ == Mode::Held) && "drive a keyed comm only while holding it");
    if (!isFiniteValue(v)) fail("a non-finite value (NaN or infinity) was written");
    value_ = v;
    has_ = true;
    notify();
  }
  // Continuous list comms (a frame's event list): appends one element in place, so a frame with n
  // appends costs n, not n^2 copies of the list. Delivered like set().
  template <class E>
    requires std::is_same_v<T, std::vector<E>>
  void append(const E& e) {
    assert(host_->computing() && "agents write comms only while a frame is computed");
    assert(kind_ == CommKind::Continuous && "append only to a continuous comm");
    if (!isFiniteValue(e)) fail("a non-finite value (NaN or infinity) was written");
    value_.push_back(e);
    has_ = true;
    notify();
  }
  // Keyed layering: an agent takes the quantity over from the keys (value unchanged until it writes).
  void hold(uint32_t holder) {
    assert(kind_ == CommKind::Keyed);
    if (mode_ == Mode::Keyed) host_->keyedOffKeys(*this);
    mode_ = Mode::Held;
    holder_ = holder;
  }
  // The agent lets go: the value stays where it was left until the next key.
  void release() {
    if (mode_ == Mode::Held) mode_ = Mode::Left;
  }
  bool held() const { return mode_ == Mode::Held; }
  bool heldBy(uint32_t holder) const { return mode_ == Mode::Held && holder_ == holder; }
  // True while the published value comes from the keys (not held, not left).
  bool followsKeys() const { return mode_ == Mode::Keyed; }

  // ---- Timeline interface ----
  bool stateful() const override { return kind_ != CommKind::Const; }
  bool needsBeginFrame() const override { return kind_ == CommKind::Keyed || transient_; }
  // A transient continuous comm goes back to its initial value at the start of every frame
  // (per-frame outputs such as event lists).
  void setTransient(bool t) { transient_ = t; }

  void beginFrame(int frame) override {
    if (kind_ == CommKind::Continuous) {
      if (transient_) {
        value_ = initial_;
        has_ = hasInitial_;
      }
      return;
    }
    if (keys_.empty()) return;
    if (mode_ != Mode::Keyed && keys_.hasKeyAt(frame)) mode_ = Mode::Keyed;
    if (mode_ != Mode::Keyed) return;
    const T v = keys_.eval(frame);
    if (!has_ || !equalValue(v, value_)) {
      value_ = v;
      has_ = true;
      notify();
    }
  }
  void resetToStart() override {
    if (kind_ == CommKind::Continuous) {
      value_ = initial_;
      has_ = hasInitial_;
    } else if (kind_ == CommKind::Keyed) {
      mode_ = Mode::Keyed;
      has_ = false;
    }
  }
  void saveState(StateWriter& w) const override {
    if (kind_ == CommKind::Continuous) {
      w.pod<uint8_t>(has_);
      if (has_) saveValue(w, value_);
    } else if (kind_ == CommKind::Keyed) {
      w.pod<uint8_t>(static_cast<uint8_t>(mode_) | (has_ ? 0x80 : 0));
      if (mode_ != Mode::Keyed) {
        w.pod(holder_);
        saveValue(w, value_);
      }
    }
  }
  bool keyedVarying() const override { return kind_ == CommKind::Keyed && keys_.size() >= 2; }
  bool keyedFollowing() const override { return mode_ == Mode::Keyed; }
  void restoreKeyed(int frame) override {
    if (kind_ != CommKind::Keyed) return;
    mode_ = Mode::Keyed;
    has_ = !keys_.empty();
    if (has_) value_ = keys_.eval(frame);
  }
  void refreshKeyed(int frame) override {
    if (kind_ == CommKind::Keyed && mode_ == Mode::Keyed && !keys_.empty()) {
      value_ = keys_.eval(frame);
      has_ = true;
    }
  }
  void loadState(StateReader& r, int frame) override {
    if (kind_ == CommKind::Continuous) {
      has_ = r.pod<uint8_t>() != 0;
      if (has_) loadValue(r, value_);
    } else if (kind_ == CommKind::Keyed) {
      const uint8_t b = r.pod<uint8_t>();
      mode_ = static_cast<Mode>(b & 0x7f);
      has_ = (b & 0x80) != 0;
      if (mode_ != Mode::Keyed) {
        r.pod(holder_);
        loadValue(r, value_);
      } else if (has_) {
        value_ = keys_.eval(frame);
      }
    }
  }

 private:
  enum class Mode : uint8_t { Keyed = 0, Held = 1, Left = 2 };

  static Interp defaultInterp() { return is_interpolable<T> ? Interp::Linear : Interp::Step; }
  static std::string num(double d) {
    std::string s = std::to_string(d);
    return s;
  }
  void checkEdit(const T& v) const {
    assert(!host_->computing() && "edits are made between frames, not by agents");
    if (!isFiniteValue(v)) fail("a non-finite value (NaN or infinity) was given");
  }
  void checkFrame(int frame) const {
    if (frame < 0) fail("a key at negative frame " + std::to_string(frame));
    if (frame >= host_->length())
      fail("a key at frame " + std::to_string(frame) + " is beyond the scene's last frame " +
           std::to_string(host_->length() - 1));
  }
  // After an edit: tell the host when the comm moved between still and varying, and keep a still
  // comm that follows its keys at its (new) constant value, since the timeline no longer
  // re-evaluates it frame by frame.
  void afterKeyEdit(const Keyframes<T>& old) {
    if ((old.keys().size() >= 2) != (keys_.keys().size() >= 2)) host_->keyedShapeChanged();
    if (mode_ == Mode::Keyed && keys_.keys().size() <= 1 && has_) {
      has_ = !keys_.empty();
      if (has_) value_ = keys_.eval(0);
    }
  }
  // Finds the first frame whose keyed value or rate of change (an object's derived velocity, which
  // looks ahead along the segment starting at the frame) differs between the old and new keys, or
  // that gained or lost a key, and stales from there.
  // Only the segments near the edited keys can differ, so the scan starts two keys before.
  void staleAfterKeyEdit(const Keyframes<T>& old, int lo, int hi) {
    if (old.empty() != keys_.empty()) {
      host_->invalidateFrom(0);
      return;
    }
    if (keys_.empty()) return;
    const int start = std::min(old.influenceStart(lo), keys_.influenceStart(lo));
    const int n = host_->length();
    for (int f = start; f < n; ++f) {
      // A key that changes no value still releases a holder there.
      if (!equalValue(old.eval(f), keys_.eval(f)) || !equalValue(old.ratePerFrame(f), keys_.ratePerFrame(f)) ||
          old.hasKeyAt(f) != keys_.hasKeyAt(f)) {
        host_->invalidateFrom(f);
        return;
      }
      // Past the edited range and both key sets' last keys, nothing more can differ.
      if (f > hi && f >= old.keys().back().frame && f >= keys_.keys().back().frame) return;
    }
  }

  T value_{};
  T initial_{};
  bool hasInitial_ = false;
  bool transient_ = false;
  Mode mode_ = Mode::Keyed;
  uint32_t holder_ = 0;
  Keyframes<T> keys_;
};

}  // namespace gp
