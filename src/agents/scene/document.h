#pragma once
// Document: what the authoring application edits — a SceneDescription and the Simulation built
// from it — with every edit a command on an undo stack (thesis 4.4, 5.5: the animator's edits are
// keyframes). The GUI holds no behaviour: each menu item, slider and drag is one call here, so
// all of it is tested headless.
//
// Two kinds of edit:
//   comm edits   a key of a keyed comm at a frame (object position, a feature, an actor's
//                attention/walking parameter) or a const comm's value (an object's flag). The
//                timeline stales the frames from the first one whose value changed; earlier frames
//                stay cached. Undo puts back exactly the key that was there (value and
//                interpolation) or removes the key if there was none.
//   scene edits  data the agents are built from (an actor's destinations, its attention
//                requests). The Simulation is rebuilt from the description and every comm edit is
//                replayed on it, so the whole animation is recomputed.
//
// Saving: the description is written with saveScene (atomically) and the comm edits, which the
// scene format cannot hold (keys of parameters and features at any frame), go to a sidecar next
// to it, SCENE.edits.json ({"format": "geppetto-edits/1", "edits": [{path, frame, value,
// interp}]}, written atomically too). open() reads the sidecar back if it exists.
#include <glm/glm.hpp>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "agents/scene/simulation.h"
#include "comms/keyframes.h"

namespace gp {

class Document {
 public:
  // A document on a description (path: where save() writes; empty: save needs a path).
  // options: the seed override and --set overrides of the command line, kept for every rebuild.
  explicit Document(SceneDescription scene, std::string path = {}, SimulationOptions options = {});
  ~Document();
  // Loads a scene file and its sidecar of edits (if any). Throws gp::Error.
  // Every command line tool that reads a scene opens it this way, so that what it simulates,
  // renders or exports includes the edits the viewer saved beside the scene.
  static std::unique_ptr<Document> open(const std::string& path, SimulationOptions options = {});
  static std::string sidecarPath(const std::string& scenePath);

  Simulation& sim() { return *sim_; }
  const SceneDescription& scene() const { return scene_; }
  const std::string& path() const { return path_; }
  // Bumped whenever the Simulation object is replaced (scene edits, undo of one): anything that
  // holds pointers into the old one must drop them.
  uint64_t generation() const { return generation_; }

  // ---- Edits. Each is one undoable command; each throws gp::Error (changing nothing) on a bad
  // path, id or frame. `frame` must be in [0, length).
  // Moves an object (or an actor's body) to `position` (m, world) at `frame`: a position key, and
  // the object stays where it was until then (frames before `frame` do not change): a resting
  // object's previous key becomes a step key; an object keyed in motion gets a step key at
  // frame-1 holding its position there (its path before stays the same to float rounding, but
  // the timeline recomputes from the first frame whose value changed in the last bit).
  // mergeWithLast: a drag in progress updates its own last command instead of adding one.
  void moveObject(const std::string& objectId, int frame, glm::vec3 position, bool mergeWithLast = false);
  // A slider: sets the numeric or boolean comm at `path` (a key at `frame` for a keyed comm, the
  // value for a const one), clamped to the comm's CommInfo range (integers rounded, booleans
  // value != 0). Returns the value written.
  double setComm(const std::string& path, int frame, double value, bool mergeWithLast = false);
  // An object's feature (objects.<id>.features.<name>), which must exist, in [0, 1].
  double setFeature(const std::string& objectId, const std::string& feature, int frame, double value,
                    bool mergeWithLast = false);
  // Destinations of an actor's walking path (m, world), inserted at `index` (-1: appended).
  void addDestination(const std::string& actorId, glm::vec3 point, int index = -1);
  void removeDestination(const std::string& actorId, size_t index);
  // An attention request for the actor's attention manager (stored in ActorDesc.requests).
  void addRequest(const std::string& actorId, const RequestDesc& request);
  // A "walk to" command (stored in ActorDesc.walks): at walk.time the actor walks to the object
  // or floor point. Throws gp::Error (changing nothing) on a time outside the scene, an unknown
  // object, the actor itself, or an actor without a walking agent.
  void addWalk(const std::string& actorId, const WalkToDesc& walk);
  // Invokes a competence (stored in ActorDesc.competences), or - when the actor already has an
  // invocation of the same file at the same time - sets the given contacts on it, so contacts can
  // be chosen one click at a time before playing. Throws gp::Error (changing nothing) on a time
  // outside the scene or a contact naming an unknown object; a competence file that cannot be
  // used is reported by the rebuilt Simulation, and then nothing changes either.
  void invokeCompetence(const std::string& actorId, const CompetenceInvocationDesc& invocation);
  // The animator's value of a secondary-action parameter of one of the actor's competence
  // invocations (5.7's per-period sliders), stored in that invocation's `params` (contact empty) or
  // `contact_params` (a per-contact parameter). `invocation` indexes ActorDesc.competences. The
  // value is kept inside the designer's range for the period (ParamConstraint::clampUser; the
  // parameter's own range where the designer gave no bound; whole-number parameters rounded).
  // Throws gp::Error (changing nothing) on an unknown actor, invocation, period, parameter or
  // contact, a per-contact parameter without a contact (or a contact for one that is not), a
  // non-finite value, or a parameter the designer fixed in that period. Returns the value stored.
  double setCompetenceParam(const std::string& actorId, size_t invocation, const std::string& period,
                            const std::string& param, const std::string& contact, double value);

  bool canUndo() const { return done_ > 0; }
  bool canRedo() const { return done_ < history_.size(); }
  std::string undoLabel() const;  // what undo would undo ("" if nothing)
  std::string redoLabel() const;
  void undo();
  void redo();
  size_t historySize() const { return history_.size(); }

  // Writes the description (saveScene, atomic) and the sidecar of comm edits (atomic).
  // An empty path: the document's path. Throws gp::Error. A successful save of the document's
  // own file removes its recovery file: the work is safe on disk.
  void save(const std::string& path = {});

  // ---- Recovery (issue 10: the application never loses an animator's work).
  // Every change (an edit, an undo, a redo) bumps the revision. The document is dirty when what
  // it holds differs from the file: undoing back to the saved state makes it clean again.
  uint64_t revision() const { return revision_; }
  bool dirty() const { return done_ != savedDone_; }
  // Where the recovery copy of a scene lives: SCENE_FOLDER/STEM.recovery.json (next to the scene,
  // so the scene's relative asset paths still resolve), with its own sidecar of edits; for a
  // document without a file, $XDG_STATE_HOME (or ~/.local/state)/geppetto/untitled.recovery.json.
  static std::string recoveryPath(const std::string& scenePath);
  static bool hasRecovery(const std::string& scenePath);
  // Autosave, called by the application's loop with its clock (seconds, monotonic): writes the
  // recovery copy when the document is dirty, has changed since the last recovery copy, and at
  // least `intervalSeconds` (> 0) have passed since that copy (or since the first call). Returns
  // true when it wrote. Throws gp::Error when the copy cannot be written (the scene is untouched).
  bool autosave(double nowSeconds, double intervalSeconds);
  // Writes the recovery copy now (atomically; the document's own file is not touched).
  void writeRecovery();
  // Removes the recovery copy (after a save, or when the animator declines to restore it).
  void discardRecovery() const;
  // Replaces this document's contents with its recovery copy (the scene and the edits in it);
  // the path stays the document's own, so saving writes the real file, and the result is dirty.
  // Throws gp::Error naming the recovery file and changes nothing if it cannot be read.
  void restoreRecovery();

  // ---- Computing in slices (the UI thread calls this once per UI frame).
  // Computes stale frames towards `frame` (then on to the end of the scene) for at most about
  // `budgetSeconds` of wall time (at least one frame when any is stale). Leaves the timeline
  // showing `frame` if it is ready. Returns the frames computed.
  int computeSlice(int frame, double budgetSeconds);
  int framesReady() const;  // frames [0, n) computed and current

 private:
  struct KeyVal {
    nlohmann::json value;
    std::optional<Interp> interp;  // nullopt: the comm's default (only for new keys)
  };
  struct KeyChange {
    std::string path;
    int frame = 0;
    std::optional<KeyVal> before, after;  // nullopt: no key there (keyed comms only)
  };
  struct CommEdit {
    std::string label;
    std::vector<KeyChange> changes;  // applied in order, undone in reverse
  };
  struct SceneEdit {
    std::string label;
    std::vector<ActorDesc> before, after;
  };
  using Command = std::variant<CommEdit, SceneEdit>;

  CommBase& commAt(const std::string& path) const;
  std::optional<KeyVal> read(CommBase& c, int frame) const;
  void write(CommBase& c, int frame, const std::optional<KeyVal>& v);
  void push(Command c, bool merge);
  void commEdit(std::string label, const std::string& path, int frame, nlohmann::json value, bool merge);
  KeyChange change(const std::string& path, int frame, std::optional<KeyVal> after);
  void sceneEdit(std::string label, std::vector<ActorDesc> after);
  size_t actorIndex(const std::string& id) const;
  void rebuild();
  void checkFrame(int frame) const;

  SceneDescription scene_;
  std::string path_;
  std::unique_ptr<Simulation> sim_;
  SimulationOptions options_;
  std::vector<KeyChange> baseline_;  // edits read from the sidecar (not undoable)
  std::vector<Command> history_;
  size_t done_ = 0;  // commands [0, done_) are applied
  uint64_t generation_ = 0;
  uint64_t revision_ = 0, recoveryRevision_ = 0;
  // The history position the file holds; kUnreachable when no undo/redo can get back to it.
  static constexpr size_t kUnreachable = ~size_t(0);
  size_t savedDone_ = 0;
  double lastAutosave_ = -1;  // s, the application's clock at the last recovery copy (or first call)

  void writeFiles(const std::string& path) const;
};

}  // namespace gp
