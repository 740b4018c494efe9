#pragma once
// CompetenceAgent (thesis 5.2-5.6): runs an actor's competence invocations (ActorDesc.competences,
// which the GUI stores too) one after the other. For each invocation, from its time on:
//  1. Finding the arguments (5.6): an object id or a position is used as given (no argument: the
//     contact's original place). "search" (5.6.1): an object the actor is aware of whose feature of
//     the contact's name it sees as 1, else an attention search for that feature; the first object
//     found. "react" (5.6.2): a peripheral vision agent watches for objects with the feature; one the
//     actor is aware of, on a collision course, starts the competence when its time to contact with
//     the interception point (in its direction of approach, at the original contact's distance)
//     equals the motion's time from its start to the contact point; the argument is then where the
//     object will be at the contact time.
//  2. Walking (5.6): when a contact with contact points is more than `kReach` from where the motion
//     had it, and the actor has a navigation agent, it first walks (a WalkRequest) to where it
//     stood relative to the contact in the original motion, facing the same way, then starts.
//  3. Running: the motion adapted to the arguments (motion_adaptation.h; object arguments are
//     followed as they move, except while held, when the place they were taken from counts), written
//     to the `action` pose layer (actors.<id>.motion.action, pose_layer.h) faded in over 0.2 s and
//     out over the last 0.3 s. At each period start, EyeAction (5.4.1): per contact in the designer's
//     order an immediate look with probability `look` (the first success wins), then for each
//     contact a monitor request with probability `monitor_start` or a purge with `monitor_stop`;
//     glance, eye movement, interval and minimum distance from the period's values. `head_still`
//     holds the attention parameter actors.<id>.attention.keep_head_still true for the period;
//     `face_forward` first sends an immediate look straight ahead and keeps the head still once it
//     faces forward (within 2 degrees). HandleAction (5.4.2) runs in Phase::Hands (handle_action.h).
//     At the end its monitor requests are purged and every held parameter is given back.
// Runs in Phase::Perception: its requests are then attended in the frame they are sent (as scene
// requests are), and the mannequin (Phase::Motion) shows the layer in the same frame.
// Publishes actors.<id>.competence.status (CompetenceStatus) for HandleAction and the dump.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "agents/agent.h"
#include "agents/attention/attention_request.h"
#include "agents/body/pose_layer.h"
#include "agents/competence/competence.h"
#include "agents/competence/motion_adaptation.h"
#include "agents/competence/user_params.h"
#include "agents/scene/actor.h"
#include "world/event.h"
#include "world/scene_file.h"
#include "world/world.h"

namespace gp {

class Timeline;
struct WalkRequest;

// A competence file with its motion, loaded once per file and shared by every invocation.
struct PreparedCompetence {
  std::string path;
  Competence competence;
  std::shared_ptr<const MotionClip> clip;
  std::shared_ptr<const MotionAdapter> adapter;
};
// Thread-safe; throws gp::Error naming the file.
std::shared_ptr<const PreparedCompetence> loadPreparedCompetence(const std::string& path);

// One invocation's competence, loaded, with the user's parameter values checked and tabled and its
// contact names checked against the competence: what building the scene checks of an invocation
// (the CompetenceAgent and `geppetto validate` both call it). Throws gp::Error naming the
// invocation's JSON path `where` (e.g. "actors[0].competences[1]") and what is wrong.
struct CheckedInvocation {
  std::shared_ptr<const PreparedCompetence> prep;
  UserParams params;
};
CheckedInvocation checkInvocation(const SceneDescription& scene, const CompetenceInvocationDesc& d, const std::string& where);

inline constexpr size_t kMaxHandledContacts = 16;  // HandleAction handles the first 16 contacts
inline constexpr float kReach = 0.5f;              // m, a contact this far from its original place is walked to

// What the running competence is doing (one value per frame, cached).
struct CompetenceStatus {
  enum Phase : int32_t { Idle = 0, Waiting, Searching, Reacting, Walking, Running };
  int32_t phase = Idle;
  int32_t invocation = -1;  // index in ActorDesc.competences
  int32_t period = -1;      // index of the current period, -1 before the first
  int32_t pad_ = 0;
  double time = 0;          // s of motion since the start
  uint32_t holdMask = 0;    // bit i: contact i's object is to be held now
  std::array<int32_t, kMaxHandledContacts> object{};   // per contact: object index, -1 for none
  std::array<uint8_t, kMaxHandledContacts> effector{}; // per contact: EndEffector that holds it
  std::array<uint8_t, 4> pad2_{};
  bool operator==(const CompetenceStatus&) const = default;
};
static_assert(sizeof(CompetenceStatus) == 112, "no implicit padding");
const char* competencePhaseName(int32_t phase);

class CompetenceAgent final : public Agent {
 public:
  // Loads every invocation's competence; throws gp::Error naming the actor, competences[i] and the
  // reason (a missing file, an unknown contact name, an object that is not in the world).
  CompetenceAgent(Actor& actor, World& world, EventLog& log, const SceneDescription& scene, const ActorDesc& desc);
  Phase phase() const override { return Phase::Perception; }
  void reset() override;
  void advanceFrame(const FrameContext& ctx) override;
  void saveState(StateWriter& w) const override;
  void loadState(StateReader& r) override;

  Comm<PoseLayer>& layer() const { return layer_; }
  Comm<CompetenceStatus>& status() const { return status_; }
  const PreparedCompetence& prepared(size_t invocation) const { return *invocations_[invocation].prep; }
  size_t invocationCount() const { return invocations_.size(); }
  // Where each resolved contact argument of the competence being walked to or run is now (world),
  // for the viewer's contact overlay; empty otherwise.
  std::vector<glm::vec3> contactPositions() const;

 private:
  struct Arg {
    enum Kind : uint8_t { Original, Object, Position, Search, React } kind = Original;
    int32_t object = -1;
    glm::vec3 position{0.0f};  // world (Position)
  };
  struct Invocation {
    std::shared_ptr<const PreparedCompetence> prep;
    int frame = 0;
    std::vector<Arg> args;  // per contact of the competence
    UserParams params;      // the values its secondary actions use (the user's, clamped; 5.7)
  };
  // Per contact, per frame (snapshot).
  struct ContactState {
    int32_t object = -1;        // resolved object, -1 for a location
    glm::vec3 world{0.0f};      // resolved location (world), or the predicted catch point (react)
    glm::vec3 frozen{0.0f};     // motion frame: where a held object was taken from
    uint8_t resolved = 0, monitoring = 0, holding = 0, fixedPoint = 0;
  };
  // The fixation the collision detector is timing (react).
  struct Fixation {
    int32_t object = -1;
    float start = 0;            // s, scene time
    float heading = 0;          // deg
    glm::vec3 eye{0.0f}, velocity{0.0f}, objPosition{0.0f}, objVelocity{0.0f};
  };
  static_assert(sizeof(Fixation) == 60, "no implicit padding");
  struct State {
    int32_t current = 0;        // the invocation being handled (== count: all done)
    int32_t phase = CompetenceStatus::Idle;
    int32_t startFrame = -1;
    int32_t period = -1;
    int32_t searchSent = 0, walkSent = 0, headStill = 0, faceForward = 0, headHeld = 0, stateHeld = 0, shouldersHeld = 0;
    glm::vec3 placePos{0.0f};   // the actor's floor point at the start (world)
    glm::quat placeRot{1, 0, 0, 0};
    Fixation fix;
    int32_t course = -1;        // the object the collision detector put on a collision course, or -1
    int32_t watched = -1;       // the approaching object the actor was asked to look at, or -1
    std::vector<ContactState> contacts;
  };

  void begin(const FrameContext& ctx);
  bool resolve(const FrameContext& ctx);    // true when every argument is known
  bool resolveReact(size_t i, const FrameContext& ctx);
  bool occluded(int32_t object) const;  // hidden from the actor's eyes by occluding objects (3.4.4)
  void run(const FrameContext& ctx);
  void finish(const FrameContext& ctx);
  void periodStart(int period, const FrameContext& ctx);
  void setHeadStill(bool still, int frame);
  glm::vec3 toMotion(const glm::vec3& w) const;
  glm::vec3 toWorld(const glm::vec3& m) const;
  glm::vec3 contactWorld(size_t i) const;  // the argument's current world position
  void publishStatus(double t);
  void event(EventType t, int32_t object);

  Actor& actor_;
  World& world_;
  EventLog& log_;
  RequestChannel channel_;
  Comm<PoseLayer>& layer_;
  Comm<CompetenceStatus>& status_;
  Comm<bool>& keepHeadStill_;
  Comm<bool>& keepShouldersStill_;
  const CommBundle* gaze_ = nullptr;
  std::vector<Invocation> invocations_;
  RandomStream rng_;
  State st_;
  // scratch
  Pose pose_;
  std::vector<RigidTransform> joints_;
  std::vector<glm::vec3> newPositions_;
};

// Adds the competence agents of an actor with invocations (the CompetenceAgent, HandleAction and a
// peripheral vision agent per "react" contact); nothing for an actor without. The one call
// Simulation makes for competences.
void addCompetenceAgents(Timeline& t, Actor& a, World& w, EventLog& log, const SceneDescription& scene, const ActorDesc& d);

// The dump's `competence` block of an actor (docs/dump-format.md), or null when it has none running.
nlohmann::json competenceRecord(const Actor& a, const SceneDescription& scene);

}  // namespace gp
