#pragma once
// The attention manager (thesis 4.4.1-4.4.5, Figures 4.3, 4.4 and 4.7): one agent per actor in
// Phase::Attention. It receives attention requests (attention_request.h) through the actor's
// request comm, arbitrates by strict priority - immediate, then monitoring, then searching, then
// undirected attention - turns the chosen request into a look (reject when too near, occluded or
// needing a head turn under keep-head-still, and choose again in the same frame; glance or gaze;
// length; eyes or not; the preferred gaze angle), moves eyes, head and shoulders (gaze_controller.h),
// tracks the target (visibility re-tests, false objects) and publishes, in actors.<id>.gaze
// (docs/attention.md and /tmp CONTRACT): head_yaw, head_pitch, shoulder_yaw, fixation,
// eyes_on_target, focus_kind, focus_object, focus_point, look, look_source, aware, plus
// look_count (looks started so far) and look_length (s, the length chosen for the current look).
// Searching publishes actors.<id>.search.{active, destination, destinations}.
#include <cstdint>
#include <vector>

#include "agents/agent.h"
#include "agents/attention/attention_request.h"
#include "agents/attention/gaze_controller.h"
#include "agents/attention/monitor_list.h"
#include "agents/scene/actor.h"
#include "world/event.h"
#include "world/world.h"

namespace gp {

enum class LookSource : int32_t { None = 0, Immediate, Monitor, Search, UndirectedForward, UndirectedObject, UndirectedRandom };
const char* lookSourceName(LookSource s);

// The point between the eyes (world, m): actors.<id>.body.eyes when the mannequin agent publishes
// it (its value from the previous frame while the attention phase runs), else the body's ground
// position raised by kEyeHeight.
constexpr float kEyeHeight = 1.66f;  // m
glm::vec3 eyePosition(const Actor& a);
// The direction the eyes look (world, unit): body.gaze_dir when published, else towards
// gaze.fixation, else the body's forward.
glm::vec3 gazeDirection(const Actor& a);
glm::vec3 bodyForward(const Actor& a);

// The same two answers from comms found once (an agent's reset) rather than by name at every call
// (two map lookups by string each): agents that ask every frame keep one of these.
class GazeSource {
 public:
  GazeSource() = default;
  explicit GazeSource(const Actor& a);
  glm::vec3 eye() const;      // = eyePosition(actor)
  glm::vec3 gazeDir() const;  // = gazeDirection(actor)

 private:
  const Actor* actor_ = nullptr;
  const Comm<glm::vec3>* eyes_ = nullptr;     // actors.<id>.body.eyes, if it exists
  const Comm<glm::vec3>* gazeDir_ = nullptr;  // actors.<id>.body.gaze_dir
  const Comm<glm::vec3>* fixation_ = nullptr; // actors.<id>.gaze.fixation
};

// The comms the attention manager publishes (bundle actors.<id>.gaze).
struct GazeComms {
  Comm<double>& headYaw;
  Comm<double>& headPitch;
  Comm<double>& shoulderYaw;
  Comm<glm::vec3>& fixation;
  Comm<bool>& eyesOnTarget;
  Comm<int>& focusKind;
  Comm<int>& focusObject;
  Comm<glm::vec3>& focusPoint;
  Comm<int>& look;
  Comm<int>& lookSource;
  Comm<std::vector<int32_t>>& aware;
  Comm<int>& lookCount;
  Comm<double>& lookLength;
  static GazeComms of(CommBundle& gaze, glm::vec3 initialFixation);
};

class AttentionManager final : public Agent {
 public:
  AttentionManager(Actor& actor, World& world, EventLog& log);
  Phase phase() const override { return Phase::Attention; }
  void reset() override;
  void advanceFrame(const FrameContext& ctx) override;
  void paramChanged(CommBase& comm) override;
  void saveState(StateWriter& w) const override;
  void loadState(StateReader& r) override;

  const MonitorList& monitors() const { return monitors_; }
  RequestChannel& channel() { return channel_; }

  // The look in progress (private state, snapshot with the frame).
  // Laid out without implicit padding, so snapshots are bit-exact.
  struct Look {
    double start = 0, end = 0;    // s
    double nextTest = 0;          // s, next visibility re-test (4.4.4, 3.4.4)
    double scanYaw = 0;           // deg, body frame, the sweeping direction of a scan
    double scanTargetYaw = 0;
    double nextSearchCheck = 0;   // s
    uint64_t requester = 0;
    glm::vec3 point{0.0f};        // location (world) or local direction (body frame)
    glm::vec3 lastVelocity{0.0f};
    glm::vec3 falsePosition{0.0f}, falseVelocity{0.0f};
    float fixY = 0;               // object: fixation height kept for the preferred angle; local: the kept pitch
    int32_t object = -1;
    int32_t failedTests = 0;
    uint32_t requestId = 0;
    LookSource source = LookSource::None;
    uint8_t active = 0;
    AttentionRequest::Target target = AttentionRequest::NoTarget;
    uint8_t glance = 0, moveEyes = 1, immediate = 0, keepAngle = 0, scan = 0, falseObject = 0;
    std::array<uint8_t, 4> pad_{};
  };
  static_assert(sizeof(Look) == 136, "no implicit padding");

 private:
  struct Params {
    double lookForward, preferredAngle, maintainAngle, glanceCentre, glanceSurround, glanceMean, glanceSd, gazeMean,
        gazeSd, moveEyes, radius, retest, sharp, scanSpeed, randomLocation;
    int failures;
    glm::vec3 defaultDir;
    GazeLimits limits;
  };
  struct SearchState {
    uint64_t requester = 0;
    uint32_t requestId = 0;
    int32_t destinations = 0;
    std::array<char, 32> feature{};
    uint8_t active = 0;
    uint8_t phase = 0;          // 0 periphery, 1 scan left, 2 scan right, 3 destination
    std::array<uint8_t, 6> pad_{};
  };
  enum class Outcome { Accepted, Rejected };

  Params params() const;
  void take(const AttentionRequest& r, double now);
  void notify(const AttentionRequest& r, RequestStatus::Kind k, EventReason why = EventReason::None, int32_t object = -1);
  void event(EventType t, EventReason why, int32_t object, double value = NAN);
  // Processing (Figure 4.7). On rejection, notifies and returns Rejected.
  Outcome process(const AttentionRequest& r, LookSource src, const Params& p, const FrameContext& ctx, bool notifyRequester);
  bool chooseMonitor(const Params& p, const FrameContext& ctx);
  bool stepSearch(const Params& p, const FrameContext& ctx, bool peripheryOnly);
  bool searchPeriphery(const Params& p, const FrameContext& ctx);
  void undirected(const Params& p, const FrameContext& ctx);
  void track(const Params& p, const FrameContext& ctx);
  glm::vec3 targetPoint(const Look& l) const;
  bool occluded(int32_t object, glm::vec3 eye) const;
  double forwardDistance(glm::vec3 p) const;
  void addAware(int32_t object);
  void publish(const Params& p, const FrameContext& ctx);

  Actor& actor_;
  GazeSource gazeSrc_;
  glm::vec3 forward_{0.0f, 0.0f, 1.0f};  // bodyForward(actor_) this frame (the body does not turn while attention runs)
  World& world_;
  EventLog& log_;
  RequestChannel channel_;
  GazeComms gaze_;
  std::vector<const CommBase*> paramComms_;  // actors.<id>.attention.*, in kAttentionParams order
  Comm<bool>& searchActive_;
  Comm<glm::vec3>& searchDestination_;
  Comm<int>& searchDestinations_;
  RandomStream rng_;
  // Private state (snapshot).
  std::vector<AttentionRequest> pending_;  // received since the last advanceFrame
  MonitorList monitors_;
  Look look_;
  GazeController gazeCtl_;
  SearchState search_;
  std::vector<int32_t> searched_;
  std::vector<int32_t> aware_;
  std::vector<RequestStatus> notices_;  // this frame's, written to the status comm
  int32_t lookCount_ = 0;
  uint8_t immediateThisFrame_ = 0;
};

// Adds the actor's perception and attention agents: its scene requests, peripheral vision and the
// attention manager (the one call Simulation makes for attention).
class Timeline;
struct ActorDesc;
void addAttentionAgents(Timeline& t, Actor& a, World& w, EventLog& log, const ActorDesc& d);

}  // namespace gp
