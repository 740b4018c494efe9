#pragma once
// Competence: a generic action built from one piece of motion (thesis 5.2-5.5, 5.7; Figures 5.1,
// 5.2). It holds
//   - the motion (a BVH file, imported onto the mannequin),
//   - contact arguments: an object or location the actor deals with, with its position in the
//     original motion; a secondary contact has no contact points (a friend to look at),
//   - contact points: an end effector touching a contact at a time, with its offset from the
//     contact and how far the contact's influence reaches when the motion is adapted (5.3.1),
//   - periods: name and start time, each running to the next start (the last to the motion's end),
//   - the secondary actions' parameters (EyeAction 5.4.1, HandleAction 5.4.2), one value per
//     period and, for the per-contact ones, per contact, each with the designer's constraints
//     (5.7): minimum, maximum, standard (starting) value, or a fixed value that excludes the rest.
// The file format is docs/competence-format.md. This header is plain data plus validation: no
// motion is read here (CompetenceDesigner and the CompetenceAgent do that).
//
// Positions in a competence are in the motion's frame: metres, y up, the floor at y = 0, the actor
// facing +z at the origin (the BVH frame of the project's motions). Times are seconds of motion
// from its first frame.
#include <cstdint>
#include <glm/glm.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mannequin/skeleton.h"

namespace gp {

// The falloff of a contact's influence with the effector's distance d from the original contact,
// x = d / radius: 1 at the contact, 0 from x = 1 on (the thesis's 1/(1 - x^2) diverges at x = 1).
enum class Falloff : uint8_t {
  Linear,      // 1 - x
  Smoothstep,  // 1 - (3x^2 - 2x^3)
  Gaussian,    // exp(-4.5 x^2) rescaled to reach 0 at x = 1 (0 at the radius, 1 at the contact)
};
const char* falloffName(Falloff f);
std::optional<Falloff> falloffFromName(std::string_view s);
// f(d) for an influence radius r (m, > 0).
double falloffWeight(Falloff f, double d, double r);

// End effectors a contact point may name: "left_hand", "right_hand", "left_foot", "right_foot".
const char* effectorName(EndEffector e);
std::optional<EndEffector> effectorFromName(std::string_view s);

// The designer's constraints on one parameter (5.7). Either `fixed` alone, or any of min, max and
// standard with min <= standard <= max; all inside the parameter's own range (CompetenceParamSpec).
struct ParamConstraint {
  std::optional<double> min, max, standard, fixed;
  bool operator==(const ParamConstraint&) const = default;
  // The value a fresh invocation starts with: fixed, else standard, else the spec's default clamped
  // into [min, max].
  double startValue(double specDefault) const;
  // A user's value kept inside the designer's range (a fixed parameter always gives `fixed`).
  double clampUser(double v) const;
};

// One secondary-action parameter: its name, whether it has a value per contact, its unit, its own
// range and default (used when the designer gives no constraint for a period).
struct CompetenceParamSpec {
  const char* name;
  const char* action;   // "eye" or "handle"
  bool perContact;
  bool integer;         // a whole number (a flag is 0/1)
  const char* unit;     // "1" for probabilities, "" for flags and choices
  double min, max, def;
  const char* doc;
};
// The parameter table, in the order files and the designer's sliders list them.
std::span<const CompetenceParamSpec> competenceParams();
const CompetenceParamSpec* findCompetenceParam(std::string_view name);

struct ContactPoint {
  EndEffector effector = EndEffector::LeftHand;
  double time = 0;              // s of motion, in [0, motion length]
  glm::vec3 offset{0.0f};       // m, motion frame: contact position - effector position at `time`
  double radius = 0.3;          // m, in (0, 10]: the influence radius of 5.3.1
  Falloff falloff = Falloff::Linear;
  bool window = false;          // true: influence only from when the effector enters the radius before `time` to when it leaves after
  bool operator==(const ContactPoint&) const = default;
};

struct ContactArg {
  std::string name;                         // unique in the competence; also the object feature searched and reacted to
  glm::vec3 position{0.0f};                 // m, motion frame: where the contact was in the original motion
  std::vector<ContactPoint> points;         // empty: a secondary contact
  std::optional<EndEffector> holdEffector;  // HandleAction's effector; absent: the first point's (or the left hand)
  bool operator==(const ContactArg&) const = default;
  bool secondary() const { return points.empty(); }
  EndEffector handleEffector() const;
};

struct Period {
  std::string name;                                           // unique in the competence
  double start = 0;                                           // s of motion, >= 0, strictly increasing
  std::map<std::string, ParamConstraint> params;              // per-period parameters (not perContact)
  std::map<std::string, std::map<std::string, ParamConstraint>> contactParams;  // contact -> parameter -> constraint
  bool operator==(const Period&) const = default;
};

struct CompetenceLimits {
  static constexpr uint64_t maxFileBytes = 4ull << 20;  // 4 MiB
  static constexpr int maxNestingDepth = 16;
  static constexpr size_t maxStringLength = 4096;        // bytes (paths)
  static constexpr size_t maxNameLength = 64;            // bytes (contact and period names)
  static constexpr size_t maxContacts = 64;
  static constexpr size_t maxPointsPerContact = 256;
  static constexpr size_t maxPeriods = 1024;
  static constexpr double maxTime = 3600;                // s of motion
  static constexpr double maxCoordinate = 1e4;           // m
};

class Competence {
 public:
  std::string name;                  // free text, shown in the GUI
  std::string motion;                // BVH path as written: relative to the competence file's folder, else the repository
  std::string rig;                   // rig mapping name (motions/rigs); empty: detected
  std::vector<ContactArg> contacts;  // in the designer's order (EyeAction tests immediate looks in this order)
  std::vector<Period> periods;       // by start time
  bool operator==(const Competence& o) const {
    return name == o.name && motion == o.motion && rig == o.rig && contacts == o.contacts && periods == o.periods;
  }

  const ContactArg* findContact(std::string_view name) const;
  int contactIndex(std::string_view name) const;  // -1 when absent
  int periodIndex(std::string_view name) const;   // -1 when absent
  // The period running at motion time t (the last whose start <= t), or -1 before the first.
  int periodAt(double t) const;
  // The designer's constraint for a parameter in a period (for a contact when the parameter is per
  // contact); an empty constraint when none was given. Throws gp::Error for an unknown name.
  ParamConstraint constraint(int period, std::string_view param, std::string_view contact = {}) const;
  // The value an invocation starts with (startValue of the constraint).
  double value(int period, std::string_view param, std::string_view contact = {}) const;

  // Checks everything (names, ranges, order, constraints); throws gp::Error("WHERE: JSON.PATH:
  // reason"), `where` starting the message.
  void validate(const std::string& where) const;
};

// Reads a competence file. Throws gp::Error("FILE: JSON.PATH: reason") (or "FILE: line L, column
// C: reason" for JSON syntax); nothing is returned on failure.
Competence loadCompetence(const std::string& path);
// Parses JSON text with the same checks; `fileName` starts every message.
Competence parseCompetenceText(std::string_view text, const std::string& fileName);
Competence parseCompetence(const nlohmann::json& doc, const std::string& fileName);
// The canonical JSON (only what was given: parse(toJson(c)) == c, and toJson of that is identical).
nlohmann::json competenceToJson(const Competence& c);
// Validates, then writes atomically (temporary file + rename); the old file is untouched on failure.
void saveCompetence(const Competence& c, const std::string& path);
// The motion file's path: absolute as it is; relative against the competence file's folder if it
// exists there, else against the repository (GEPPETTO_SOURCE_DIR).
std::string resolveCompetenceMotion(const std::string& competencePath, const std::string& motion);

}  // namespace gp
