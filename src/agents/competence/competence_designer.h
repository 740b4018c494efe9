#pragma once
// CompetenceDesigner: the programmatic side of the designer's dialog (thesis 5.5, Figure 5.4; the
// GUI's dialog calls exactly these). The designer loads a motion, scrubs it, names periods at
// times, places a place-holder where a contact was in the motion and makes it a contact argument,
// adds contact points (an end effector at a time; the offset is measured from the motion), sets
// per-period parameters and their constraints, and saves.
// Every call validates first and throws gp::Error naming what is wrong; a failed call changes
// nothing.
#include <memory>
#include <string>

#include "agents/competence/competence.h"
#include "agents/competence/motion_adaptation.h"

namespace gp {

class CompetenceDesigner {
 public:
  CompetenceDesigner() = default;
  // Opens an existing competence file (its motion is loaded too).
  static CompetenceDesigner open(const std::string& path);

  // Loads the motion (BVH; retargeted unless on the mannequin; `rig` as in scene play blocks).
  // `motionAsWritten` is what the file will store (relative to where it is saved, or absolute);
  // `resolvedPath` the file read now (defaults to motionAsWritten).
  void loadMotion(const std::string& motionAsWritten, const std::string& rig = "", const std::string& resolvedPath = "");
  bool hasMotion() const { return clip_ != nullptr; }
  double motionLength() const;  // s
  const MotionClip& clip() const { return *clip_; }

  // Periods: added at a time (kept sorted by start; two periods cannot start together).
  void addPeriod(const std::string& name, double start);
  void renamePeriod(const std::string& from, const std::string& to);
  void movePeriod(const std::string& name, double start);
  void removePeriod(const std::string& name);

  // Contact arguments, at the place-holder's position (motion frame, m).
  void addContact(const std::string& name, const glm::vec3& placeholder);
  void moveContact(const std::string& name, const glm::vec3& placeholder);
  void renameContact(const std::string& from, const std::string& to);
  void removeContact(const std::string& name);
  void setHoldEffector(const std::string& contact, EndEffector e);
  // A contact point: `effector` touches `contact` at motion time `time`; the offset is the contact
  // position minus the effector's point at that time. Returns the point's index in the contact.
  size_t addContactPoint(const std::string& contact, EndEffector effector, double time, double radius = 0.3,
                         Falloff falloff = Falloff::Linear, bool window = false);
  void removeContactPoint(const std::string& contact, size_t index);

  // A parameter's constraint in a period (contact: for per-contact parameters). An empty
  // constraint removes it (the parameter takes its default there).
  void setParam(const std::string& period, const std::string& param, const ParamConstraint& c, const std::string& contact = "");
  // The same value in every period.
  void setParamAll(const std::string& param, const ParamConstraint& c, const std::string& contact = "");

  const Competence& competence() const { return comp_; }
  void setName(const std::string& n) { comp_.name = n; }
  // Validates and saves atomically.
  void save(const std::string& path) const;
  // The adapter for the current state (to preview an adaptation).
  MotionAdapter adapter() const;

 private:
  void commit(Competence next);  // validates `next` against the motion, then takes it
  Competence comp_;
  std::shared_ptr<const MotionClip> clip_;
};

}  // namespace gp
