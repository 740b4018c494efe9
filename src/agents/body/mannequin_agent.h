#pragma once
// MannequinAgent (Phase::Motion): poses one actor's mannequin every frame (thesis A.3, the Natural
// Movement agent's playback, and 4.4.5's gaze applied on top of it).
//  1. The clips the scene's `play` blocks give (ActorDesc.play), blended by a MotionPlayer; the
//     standing rest pose when none plays. A play starting after time 0 fades in over 0.25 s from
//     what was there (standing or the previous clip); one at time 0 starts fully.
//  2. The root is placed from the actor's body object: its position is the point on the ground,
//     its orientation the heading; the global root transform puts the hips hipHeight above it.
//     Then the pose layers other agents publish (pose_layer.h: `motion.walk`, then
//     `motion.action`) are blended in by their weights, root included.
//  3. When the attention manager's comms exist (actors.<id>.gaze, docs CONTRACT): the torso turns
//     by shoulder_yaw, the neck and head by the rest of head_yaw and by head_pitch (shared 40/60
//     and clamped to the neck and head limits), composed on the clip; the eyes fixate `fixation`
//     when eyes_on_target (stopping at the eye limits), else look straight ahead in the head.
//     Without the gaze comms the head and eyes stay as the clip has them.
//  4. Publishes the actors.<id>.body comms (continuous; initialised before frame 0 from the pose at
//     time 0 so readers of the previous frame have values in frame 0):
//       eyes, head            vec3 world, the point between the eye centres (the dump's `head`)
//       left_hand, right_hand vec3 world, the centre of the palm
//       left_foot, right_foot vec3 world, the lowest point of the sole
//       pelvis                vec3 world, the pelvis joint
//       head_orientation, left_hand_orientation, right_hand_orientation   quat world
//       gaze_dir              vec3 unit world, the mean forward axis of the two eyes
//       eyes_clamped          bool, an eye stopped at its limit this frame
//       pose                  BodyPose (mannequin/body_pose.h): root transform + joint rotations
// The agent keeps no private state: every frame is a function of the scene time and the comms it
// reads, so it has nothing to snapshot.
#include <memory>
#include <vector>

#include "agents/agent.h"
#include "agents/body/pose_layer.h"
#include "agents/scene/actor.h"
#include "mannequin/body_pose.h"
#include "mannequin/motion_clip.h"
#include "world/scene_file.h"

namespace gp {

class Timeline;

// Points of the mannequin's body the comms report (metres, in the named joint's frame).
struct BodyLandmarks {
  glm::vec3 leftPalm{-0.02f, -0.085f, 0.0f};   // palm centre in the left hand's frame
  glm::vec3 rightPalm{0.02f, -0.085f, 0.0f};   // palm centre in the right hand's frame
  static BodyLandmarks forHeight(float height);  // scaled by height / 1.75
};

// Everything published about one pose (what the comms hold).
struct BodyReport {
  glm::vec3 eyes{0.0f}, head{0.0f}, leftHand{0.0f}, rightHand{0.0f}, leftFoot{0.0f}, rightFoot{0.0f}, pelvis{0.0f};
  glm::quat headOrientation{1, 0, 0, 0}, leftHandOrientation{1, 0, 0, 0}, rightHandOrientation{1, 0, 0, 0};
  glm::vec3 gazeDir{0, 0, 1};
};
// Measures a mannequin pose placed by `root` (world).
BodyReport measureBody(const Skeleton& mannequin, const Pose& pose, const RigidTransform& root);
// The same with the figure's scale (leg length / 0.86 m) given and a scratch vector for the joints.
BodyReport measureBody(const Skeleton& mannequin, const Pose& pose, const RigidTransform& root, float scale,
                       std::vector<RigidTransform>& scratch);

// The gaze the attention manager asks for (CONTRACT.md), in degrees.
struct GazeGoal {
  double headYaw = 0, headPitch = 0, shoulderYaw = 0;  // deg, relative to the pelvis heading
  bool eyesOnTarget = false;
  glm::vec3 fixation{0.0f};  // world
};
// Applies a gaze goal on top of `pose` (see 3. above). Returns true when an eye hit its limit.
bool applyGaze(const Skeleton& mannequin, Pose& pose, const RigidTransform& root, const GazeGoal& g);

class MannequinAgent final : public Agent {
 public:
  // Loads the actor's clips (shared between actors, motion_library.h). Throws gp::Error naming the
  // actor and play[i] when a clip cannot be used.
  MannequinAgent(Actor& actor, const SceneDescription& scene, const ActorDesc& desc);

  Phase phase() const override { return Phase::Motion; }
  void reset() override;
  void advanceFrame(const FrameContext& ctx) override;

  const Skeleton& skeleton() const { return skeleton_; }
  const MotionPlayer& player() const { return player_; }
  Comm<BodyPose>& pose() const { return *pose_; }
  // The global root transform for the body object's current position and orientation.
  RigidTransform rootTransform() const;

 private:
  void bindGaze();
  // The pose at scene time `t` before gaze (a clip, or standing).
  void basePose(double t, Pose& out) const;
  void publish(const BodyReport& r, bool clamped, const BodyPose& bp, bool initial);

  Actor& actor_;
  Skeleton skeleton_ = Skeleton::mannequin();
  float hipHeight_;
  float scale_;  // leg length / 0.86 m: 1 for the standard figure
  MotionPlayer player_;
  Pose rest_;
  Comm<glm::vec3>*eyes_, *head_, *leftHand_, *rightHand_, *leftFoot_, *rightFoot_, *pelvis_, *gazeDir_;
  Comm<glm::quat>*headOri_, *leftHandOri_, *rightHandOri_;
  Comm<bool>* eyesClamped_;
  Comm<BodyPose>* pose_;
  // The attention manager's comms (null when there is none).
  const Comm<double>*headYaw_ = nullptr, *headPitch_ = nullptr, *shoulderYaw_ = nullptr;
  const Comm<bool>* eyesOnTarget_ = nullptr;
  const Comm<glm::vec3>* fixation_ = nullptr;
  // Pose layers other agents publish (pose_layer.h), in kPoseLayerNames order; null when absent.
  std::array<const Comm<PoseLayer>*, kPoseLayerNames.size()> layers_{};
  Pose work_;                          // scratch, not state
  std::vector<RigidTransform> joints_;  // scratch, not state
};

// Adds the mannequin agent of `actor` to the timeline (the call Simulation makes for each actor).
MannequinAgent& addMannequinAgent(Timeline& timeline, Actor& actor, const SceneDescription& scene, const ActorDesc& desc);

}  // namespace gp
