#include "agents/scene/document.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "agents/competence/competence.h"
#include "comms/comm_bundle.h"

namespace gp {

namespace {

// Calls fn(Comm<T>&) for the value types the editor can key; throws for any other.
template <class F>
void dispatch(CommBase& c, F&& fn) {
  const std::type_info& t = c.type();
  if (t == typeid(double)) fn(static_cast<Comm<double>&>(c));
  else if (t == typeid(float)) fn(static_cast<Comm<float>&>(c));
  else if (t == typeid(int)) fn(static_cast<Comm<int>&>(c));
  else if (t == typeid(bool)) fn(static_cast<Comm<bool>&>(c));
  else if (t == typeid(glm::vec3)) fn(static_cast<Comm<glm::vec3>&>(c));
  else if (t == typeid(glm::quat)) fn(static_cast<Comm<glm::quat>&>(c));
  else if (t == typeid(std::string)) fn(static_cast<Comm<std::string>&>(c));
  else throw Error("comm '" + c.path() + "' holds " + c.typeText() + ", which the editor cannot set");
}

const char* interpName(Interp i) {
  switch (i) {
    case Interp::Step: return "step";
    case Interp::Linear: return "linear";
    case Interp::Hermite: return "hermite";
  }
  return "linear";
}
std::optional<Interp> interpFromName(const std::string& s) {
  if (s == "step") return Interp::Step;
  if (s == "linear") return Interp::Linear;
  if (s == "hermite") return Interp::Hermite;
  return std::nullopt;
}

// Atomic text write: temporary file in the same folder, fsync, rename.
void writeAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw Error(path + ": cannot create the temporary file " + tmp);
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n <= 0) {
      ::close(fd);
      std::remove(tmp.c_str());
      throw Error(path + ": writing the temporary file failed; the previous file is untouched");
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    std::remove(tmp.c_str());
    throw Error(path + ": flushing the temporary file failed; the previous file is untouched");
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw Error(path + ": renaming the temporary file failed; the previous file is untouched");
  }
}

// The simulation of a scene; an error building it (an invocation's unknown parameter, a missing
// motion) names the scene file first, as the scene loader's errors do. `path` empty: as thrown.
std::unique_ptr<Simulation> buildSimulation(const SceneDescription& scene, const SimulationOptions& options, const std::string& path) {
  try {
    return std::make_unique<Simulation>(scene, options);
  } catch (const Error& e) {
    const std::string what = e.what();
    if (path.empty() || what.rfind(path + ":", 0) == 0) throw;
    throw Error(path + ": " + what);
  }
}

}  // namespace

Document::Document(SceneDescription scene, std::string path, SimulationOptions options)
    : scene_(std::move(scene)), path_(std::move(path)), options_(std::move(options)) {
  sim_ = buildSimulation(scene_, options_, path_);
}

Document::~Document() = default;

std::string Document::sidecarPath(const std::string& scenePath) {
  std::filesystem::path p(scenePath);
  return (p.parent_path() / (p.stem().string() + ".edits.json")).string();
}

std::unique_ptr<Document> Document::open(const std::string& path, SimulationOptions options) {
  auto d = std::make_unique<Document>(loadScene(path), path, std::move(options));
  const std::string side = sidecarPath(path);
  if (!std::filesystem::exists(side)) return d;
  std::ifstream in(side);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw Error(side + ": " + e.what());
  }
  if (!j.is_object() || j.value("format", "") != "geppetto-edits/1" || !j.contains("edits") || !j["edits"].is_array())
    throw Error(side + ": not a geppetto-edits/1 file (format and edits[] expected)");
  std::vector<KeyChange> edits;
  for (size_t i = 0; i < j["edits"].size(); ++i) {
    const auto& e = j["edits"][i];
    const std::string where = side + ": edits[" + std::to_string(i) + "]";
    if (!e.is_object() || !e.contains("path") || !e["path"].is_string() || !e.contains("frame") ||
        !e["frame"].is_number_integer() || !e.contains("value"))
      throw Error(where + ": expected {path, frame, value[, interp]}");
    KeyChange c;
    c.path = e["path"].get<std::string>();
    c.frame = e["frame"].get<int>();
    if (!e["value"].is_null()) {
      KeyVal k{e["value"], std::nullopt};
      if (e.contains("interp")) {
        k.interp = e["interp"].is_string() ? interpFromName(e["interp"].get<std::string>()) : std::nullopt;
        if (!k.interp) throw Error(where + ".interp: expected step, linear or hermite");
      }
      c.after = k;
    }
    try {
      d->checkFrame(c.frame);
      d->write(d->commAt(c.path), c.frame, c.after);
    } catch (const Error& err) {
      throw Error(where + ": " + err.what());
    }
    edits.push_back(std::move(c));
  }
  d->baseline_ = std::move(edits);
  return d;
}

void Document::checkFrame(int frame) const {
  if (frame < 0 || frame >= scene_.frames)
    throw Error("frame " + std::to_string(frame) + " is outside the scene [0, " + std::to_string(scene_.frames - 1) + "]");
}

CommBase& Document::commAt(const std::string& path) const { return sim_->timeline().root().comm(path); }

std::optional<Document::KeyVal> Document::read(CommBase& c, int frame) const {
  std::optional<KeyVal> out;
  dispatch(c, [&](auto& comm) {
    if (c.kind() == CommKind::Keyed) {
      if (const auto* k = comm.keys().at(frame)) out = KeyVal{toJsonValue(k->value), k->interp};
    } else if (c.kind() == CommKind::Const) {
      out = KeyVal{comm.toJson(), std::nullopt};
    } else {
      throw Error("comm '" + c.path() + "' is computed by agents (continuous) and cannot be edited");
    }
  });
  return out;
}

void Document::write(CommBase& c, int frame, const std::optional<KeyVal>& v) {
  dispatch(c, [&](auto& comm) {
    using T = std::decay_t<decltype(*comm.ptr())>;
    if (c.kind() == CommKind::Continuous)
      throw Error("comm '" + c.path() + "' is computed by agents (continuous) and cannot be edited");
    if (!v) {
      if (c.kind() == CommKind::Keyed && comm.keys().hasKeyAt(frame)) comm.removeKey(frame);
      return;
    }
    T x{};
    if (!fromJsonValue(v->value, x))
      throw Error("comm '" + c.path() + "': expected " + typeDescription<T>() + ", got " + v->value.dump());
    if (c.kind() == CommKind::Const) comm.setConst(x);
    else comm.setKey(frame, x, v->interp);
  });
}

void Document::push(Command c, bool merge) {
  if (savedDone_ != kUnreachable && savedDone_ > done_) savedDone_ = kUnreachable;  // the saved state is being dropped
  history_.resize(done_);  // a new edit drops what could have been redone
  if (merge && !history_.empty()) {
    auto* last = std::get_if<CommEdit>(&history_.back());
    auto* now = std::get_if<CommEdit>(&c);
    // The same drag: the main (last) change's target moves on; its first `before` stays.
    if (last && now && !last->changes.empty() && now->changes.size() == 1 &&
        last->changes.back().path == now->changes.back().path && last->changes.back().frame == now->changes.back().frame) {
      last->changes.back().after = now->changes.back().after;
      if (savedDone_ == done_) savedDone_ = kUnreachable;  // the saved state included the old target
      ++revision_;
      return;
    }
  }
  history_.push_back(std::move(c));
  done_ = history_.size();
  ++revision_;
}

Document::KeyChange Document::change(const std::string& path, int frame, std::optional<KeyVal> after) {
  CommBase& c = commAt(path);
  KeyChange k{path, frame, read(c, frame), std::move(after)};
  write(c, frame, k.after);
  return k;
}

void Document::commEdit(std::string label, const std::string& path, int frame, nlohmann::json value, bool merge) {
  checkFrame(frame);
  CommBase& c = commAt(path);
  const auto before = read(c, frame);
  // A key replaced keeps its interpolation; a new key takes the comm's default.
  KeyVal after{std::move(value), before && c.kind() == CommKind::Keyed ? before->interp : std::nullopt};
  CommEdit e{std::move(label), {}};
  e.changes.push_back(change(path, frame, std::move(after)));
  push(std::move(e), merge);
}

void Document::moveObject(const std::string& objectId, int frame, glm::vec3 position, bool merge) {
  PhysicalObject* o = sim_->world().find(objectId);
  if (!o) throw Error("move: there is no object '" + objectId + "'");
  if (!std::isfinite(position.x) || !std::isfinite(position.y) || !std::isfinite(position.z))
    throw Error("move " + objectId + ": a non-finite position");
  checkFrame(frame);
  const std::string path = "objects." + objectId + ".position";
  const Keyframes<glm::vec3> keys = o->position.keys();  // a copy: the changes below edit them
  const bool continuing = merge && canUndo() && std::holds_alternative<CommEdit>(history_[done_ - 1]) &&
                          !std::get<CommEdit>(history_[done_ - 1]).changes.empty() &&
                          std::get<CommEdit>(history_[done_ - 1]).changes.back().path == path &&
                          std::get<CommEdit>(history_[done_ - 1]).changes.back().frame == frame;
  if (continuing) {
    commEdit("move " + objectId, path, frame, toJsonValue(position), true);
    return;
  }
  CommEdit e{"move " + objectId, {}};
  // Keep the frames before `frame` as they are: find the key before it.
  const Key<glm::vec3>* prev = nullptr;
  for (const auto& k : keys.keys())
    if (k.frame < frame) prev = &k;
  if (prev && !keys.hasKeyAt(frame)) {
    bool constant = true;
    for (int f = prev->frame + 1; f < frame && constant; ++f) constant = equalValue(keys.eval(f), prev->value);
    if (constant) {
      if (prev->interp != Interp::Step)
        e.changes.push_back(change(path, prev->frame, KeyVal{toJsonValue(prev->value), Interp::Step}));
    } else if (frame - 1 > prev->frame) {
      e.changes.push_back(change(path, frame - 1, KeyVal{toJsonValue(keys.eval(frame - 1)), Interp::Step}));
    }
  }
  const auto before = read(o->position, frame);
  e.changes.push_back(change(path, frame, KeyVal{toJsonValue(position), before ? before->interp : std::nullopt}));
  push(std::move(e), false);
}

double Document::setComm(const std::string& path, int frame, double value, bool merge) {
  if (!std::isfinite(value)) throw Error("comm '" + path + "': a non-finite value");
  CommBase& c = commAt(path);
  const CommInfo& info = c.info();
  double v = std::clamp(value, info.min, info.max);
  nlohmann::json j;
  const std::type_info& t = c.type();
  if (t == typeid(double) || t == typeid(float)) {
    j = v;
  } else if (t == typeid(int)) {
    v = std::round(v);
    if (v > info.max) v -= 1;  // rounding must not leave the range
    if (v < info.min) v += 1;
    j = static_cast<int>(v);
  } else if (t == typeid(bool)) {
    v = v != 0 ? 1 : 0;
    j = v != 0;
  } else {
    throw Error("comm '" + path + "' holds " + c.typeText() + ", not a number or a flag a slider can set");
  }
  commEdit("set " + path, path, frame, std::move(j), merge);
  return v;
}

double Document::setFeature(const std::string& objectId, const std::string& feature, int frame, double value,
                            bool merge) {
  const PhysicalObject* o = sim_->world().find(objectId);
  if (!o) throw Error("feature: there is no object '" + objectId + "'");
  if (!o->features().find(feature)) throw Error("object '" + objectId + "' has no feature '" + feature + "'");
  return setComm("objects." + objectId + ".features." + feature, frame, value, merge);
}

size_t Document::actorIndex(const std::string& id) const {
  for (size_t i = 0; i < scene_.actors.size(); ++i)
    if (scene_.actors[i].id == id) return i;
  throw Error("there is no actor '" + id + "'");
}

void Document::sceneEdit(std::string label, std::vector<ActorDesc> after) {
  SceneEdit e{std::move(label), scene_.actors, std::move(after)};
  scene_.actors = e.after;
  try {
    rebuild();
  } catch (...) {
    scene_.actors = e.before;
    rebuild();
    throw;
  }
  push(std::move(e), false);
}

void Document::addDestination(const std::string& actorId, glm::vec3 point, int index) {
  const size_t a = actorIndex(actorId);
  if (!std::isfinite(point.x) || !std::isfinite(point.y) || !std::isfinite(point.z) ||
      glm::any(glm::greaterThan(glm::abs(point), glm::vec3(float(SceneLimits::maxCoordinate)))))
    throw Error("destination for " + actorId + ": outside the world");
  std::vector<ActorDesc> after = scene_.actors;
  auto& d = after[a].destinations;
  if (index < 0 || static_cast<size_t>(index) > d.size()) index = static_cast<int>(d.size());
  d.insert(d.begin() + index, point);
  sceneEdit("add a destination for " + actorId, std::move(after));
}

void Document::removeDestination(const std::string& actorId, size_t index) {
  const size_t a = actorIndex(actorId);
  std::vector<ActorDesc> after = scene_.actors;
  auto& d = after[a].destinations;
  if (index >= d.size())
    throw Error(actorId + " has no destination " + std::to_string(index) + " (it has " + std::to_string(d.size()) + ")");
  d.erase(d.begin() + static_cast<std::ptrdiff_t>(index));
  sceneEdit("remove a destination of " + actorId, std::move(after));
}

void Document::addRequest(const std::string& actorId, const RequestDesc& request) {
  const size_t a = actorIndex(actorId);
  if (request.time < 0 || request.time > scene_.length()) throw Error("request for " + actorId + ": time outside the scene");
  if (request.target == RequestDesc::Object && !sim_->world().find(request.object))
    throw Error("request for " + actorId + ": there is no object '" + request.object + "'");
  std::vector<ActorDesc> after = scene_.actors;
  after[a].requests.push_back(request);
  sceneEdit("request for " + actorId, std::move(after));
}

void Document::addWalk(const std::string& actorId, const WalkToDesc& walk) {
  const size_t a = actorIndex(actorId);
  if (!(walk.time >= 0 && walk.time <= scene_.length())) throw Error("walk for " + actorId + ": time outside the scene");
  if (!walk.object.empty() && !sim_->world().find(walk.object))
    throw Error("walk for " + actorId + ": there is no object '" + walk.object + "'");
  if (walk.object == actorId) throw Error("walk for " + actorId + ": an actor cannot walk to itself");
  if (!sim_->timeline().root().find("actors." + actorId + ".walk.request"))
    throw Error("walk for " + actorId + ": the actor has no walking agent");
  std::vector<ActorDesc> after = scene_.actors;
  after[a].walks.push_back(walk);
  sceneEdit("walk for " + actorId, std::move(after));
}

void Document::invokeCompetence(const std::string& actorId, const CompetenceInvocationDesc& inv) {
  const size_t a = actorIndex(actorId);
  if (!(inv.time >= 0 && inv.time <= scene_.length())) throw Error("competence for " + actorId + ": time outside the scene");
  if (inv.file.empty()) throw Error("competence for " + actorId + ": no competence file");
  for (const auto& [name, arg] : inv.contacts)
    if (auto* id = std::get_if<std::string>(&arg); id && !sim_->world().find(*id))
      throw Error("competence for " + actorId + ": contact '" + name + "': there is no object '" + *id + "'");
  std::vector<ActorDesc> after = scene_.actors;
  auto& list = after[a].competences;
  auto same = std::find_if(list.begin(), list.end(), [&](const CompetenceInvocationDesc& c) {
    return c.file == inv.file && std::fabs(c.time - inv.time) < 0.5 / scene_.fps;
  });
  if (same != list.end()) {
    for (const auto& [name, arg] : inv.contacts) same->contacts[name] = arg;
  } else {
    list.push_back(inv);
  }
  sceneEdit("competence for " + actorId, std::move(after));
}

double Document::setCompetenceParam(const std::string& actorId, size_t invocation, const std::string& period,
                                   const std::string& param, const std::string& contact, double value) {
  const size_t a = actorIndex(actorId);
  const auto& list = scene_.actors[a].competences;
  const std::string where = "competence parameter for " + actorId;
  if (invocation >= list.size())
    throw Error(where + ": there is no invocation " + std::to_string(invocation) + " (the actor has " +
                std::to_string(list.size()) + ")");
  if (!std::isfinite(value)) throw Error(where + ": " + param + ": a non-finite value");
  const CompetenceInvocationDesc& inv = list[invocation];
  const Competence c = loadCompetence(resolveAssetPath(scene_, inv.file));
  const std::string in = inv.file + ", period '" + period + "'";
  const int pi = c.periodIndex(period);
  if (pi < 0) throw Error(where + ": the competence " + inv.file + " has no period '" + period + "'");
  const CompetenceParamSpec* spec = findCompetenceParam(param);
  if (!spec) throw Error(where + ": the competence " + inv.file + " has no parameter '" + param + "'");
  if (spec->perContact && contact.empty()) throw Error(where + ": " + param + " is set per contact: name the contact");
  if (!spec->perContact && !contact.empty()) throw Error(where + ": " + param + " is not a per-contact parameter");
  if (!contact.empty() && !c.findContact(contact))
    throw Error(where + ": the competence " + inv.file + " has no contact '" + contact + "'");
  const ParamConstraint k = c.constraint(pi, param, contact);
  if (k.fixed)
    throw Error(where + ": " + param + (contact.empty() ? "" : " (" + contact + ")") + " is fixed by the designer at " +
                std::to_string(*k.fixed) + " in " + in);
  double v = std::clamp(k.clampUser(value), k.min.value_or(spec->min), k.max.value_or(spec->max));
  if (spec->integer) v = std::clamp(std::round(v), std::ceil(k.min.value_or(spec->min)), std::floor(k.max.value_or(spec->max)));
  std::vector<ActorDesc> after = scene_.actors;
  CompetenceInvocationDesc& out = after[a].competences[invocation];
  if (contact.empty()) out.params[period][param] = v;
  else out.contactParams[period][contact][param] = v;
  sceneEdit("set " + param + (contact.empty() ? "" : " (" + contact + ")") + " in " + period + " for " + actorId, std::move(after));
  return v;
}

void Document::rebuild() {
  auto sim = buildSimulation(scene_, options_, path_);
  sim_.swap(sim);
  ++generation_;
  auto replay = [&](const KeyChange& k) { write(commAt(k.path), k.frame, k.after); };
  for (const KeyChange& k : baseline_) replay(k);
  for (size_t i = 0; i < done_; ++i)
    if (auto* e = std::get_if<CommEdit>(&history_[i]))
      for (const KeyChange& k : e->changes) replay(k);
}

std::string Document::undoLabel() const {
  if (!canUndo()) return {};
  return std::visit([](const auto& c) { return c.label; }, history_[done_ - 1]);
}
std::string Document::redoLabel() const {
  if (!canRedo()) return {};
  return std::visit([](const auto& c) { return c.label; }, history_[done_]);
}

void Document::undo() {
  if (!canUndo()) return;
  Command& c = history_[done_ - 1];
  --done_;
  ++revision_;
  if (auto* e = std::get_if<CommEdit>(&c)) {
    for (auto k = e->changes.rbegin(); k != e->changes.rend(); ++k) write(commAt(k->path), k->frame, k->before);
  } else {
    scene_.actors = std::get<SceneEdit>(c).before;
    rebuild();
  }
}

void Document::redo() {
  if (!canRedo()) return;
  Command& c = history_[done_];
  ++done_;
  ++revision_;
  if (auto* e = std::get_if<CommEdit>(&c)) {
    for (const KeyChange& k : e->changes) write(commAt(k.path), k.frame, k.after);
  } else {
    scene_.actors = std::get<SceneEdit>(c).after;
    rebuild();
  }
}

void Document::save(const std::string& path) {
  const std::string p = path.empty() ? path_ : path;
  if (p.empty()) throw Error("save: the document has no file name");
  writeFiles(p);
  if (path_.empty()) path_ = p;
  if (p == path_) {
    savedDone_ = done_;
    discardRecovery();
  }
}

void Document::writeFiles(const std::string& p) const {
  nlohmann::json edits = nlohmann::json::array();
  auto add = [&](const KeyChange& e) {
    nlohmann::json j{{"path", e.path}, {"frame", e.frame}, {"value", e.after ? e.after->value : nlohmann::json()}};
    if (e.after && e.after->interp) j["interp"] = interpName(*e.after->interp);
    edits.push_back(std::move(j));
  };
  for (const KeyChange& k : baseline_) add(k);
  for (size_t i = 0; i < done_; ++i)
    if (auto* e = std::get_if<CommEdit>(&history_[i]))
      for (const KeyChange& k : e->changes) add(k);
  saveScene(scene_, p);
  const std::string side = sidecarPath(p);
  if (edits.empty()) {
    std::error_code ec;
    std::filesystem::remove(side, ec);  // no edits: no stale sidecar either
  } else {
    writeAtomically(side, nlohmann::json{{"format", "geppetto-edits/1"}, {"edits", edits}}.dump(1) + "\n");
  }
}

std::string Document::recoveryPath(const std::string& scenePath) {
  namespace fs = std::filesystem;
  if (scenePath.empty()) {
    fs::path dir;
    if (const char* x = std::getenv("XDG_STATE_HOME"); x && *x) dir = x;
    else if (const char* h = std::getenv("HOME"); h && *h) dir = fs::path(h) / ".local" / "state";
    else dir = fs::temp_directory_path();
    return (dir / "geppetto" / "untitled.recovery.json").string();
  }
  const fs::path p(scenePath);
  return (p.parent_path() / (p.stem().string() + ".recovery.json")).string();
}

bool Document::hasRecovery(const std::string& scenePath) {
  std::error_code ec;
  return std::filesystem::exists(recoveryPath(scenePath), ec);
}

void Document::writeRecovery() {
  const std::string r = recoveryPath(path_);
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(r).parent_path(), ec);
  try {
    writeFiles(r);
  } catch (const Error& e) {
    throw Error(std::string("autosave: could not write the recovery copy (the scene file is untouched): ") + e.what());
  }
  recoveryRevision_ = revision_;
}

bool Document::autosave(double now, double interval) {
  if (lastAutosave_ < 0) lastAutosave_ = now;
  if (!dirty() || revision_ == recoveryRevision_ || now - lastAutosave_ < interval) return false;
  writeRecovery();
  lastAutosave_ = now;
  return true;
}

void Document::discardRecovery() const {
  const std::string r = recoveryPath(path_);
  std::error_code ec;
  std::filesystem::remove(r, ec);
  std::filesystem::remove(sidecarPath(r), ec);
}

void Document::restoreRecovery() {
  const std::string r = recoveryPath(path_);
  if (!hasRecovery(path_)) throw Error(r + ": there is no recovery copy to restore");
  std::unique_ptr<Document> d = open(r);  // throws naming the file, before anything here changes
  scene_ = d->scene_;
  baseline_ = d->baseline_;
  history_.clear();
  done_ = 0;
  savedDone_ = kUnreachable;  // what we hold is not what the file holds
  sim_ = std::move(d->sim_);
  ++generation_;
  ++revision_;
  recoveryRevision_ = revision_;  // what is on disk as the recovery copy is what we hold
}

int Document::framesReady() const { return std::min(sim_->timeline().validEnd(), scene_.frames); }

int Document::computeSlice(int frame, double budgetSeconds) {
  using Clock = std::chrono::steady_clock;
  Timeline& t = sim_->timeline();
  frame = std::clamp(frame, 0, scene_.frames - 1);
  const auto start = Clock::now();
  int computed = 0;
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  // First the frame being looked at, then ahead to the end of the scene.
  while (t.validEnd() < scene_.frames && (computed == 0 || elapsed() < budgetSeconds)) {
    const int target = t.validEnd() <= frame ? frame : scene_.frames - 1;
    t.stepTowards(target, 1);
    ++computed;
  }
  if (frame < t.validEnd() && t.frame() != frame) t.goTo(frame);
  return computed;
}

}  // namespace gp
