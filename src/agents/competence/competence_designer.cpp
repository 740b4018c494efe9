#include "agents/competence/competence_designer.h"

#include <algorithm>

#include "agents/body/motion_library.h"
#include "comms/error.h"

namespace gp {

CompetenceDesigner CompetenceDesigner::open(const std::string& path) {
  CompetenceDesigner d;
  Competence c = loadCompetence(path);
  d.clip_ = loadMotionShared(resolveCompetenceMotion(path, c.motion), c.rig);
  d.comp_ = std::move(c);
  return d;
}

void CompetenceDesigner::loadMotion(const std::string& written, const std::string& rig, const std::string& resolved) {
  auto clip = loadMotionShared(resolved.empty() ? written : resolved, rig);
  if (clip->empty()) throw Error((resolved.empty() ? written : resolved) + ": the motion has no frames");
  Competence next = comp_;
  next.motion = written;
  next.rig = rig;
  const double len = clip->duration();
  for (const Period& p : next.periods)
    if (p.start > len) throw Error("period '" + p.name + "' starts after the end of the new motion");
  clip_ = std::move(clip);
  comp_ = std::move(next);
}

double CompetenceDesigner::motionLength() const {
  if (!clip_) throw Error("competence designer: no motion loaded");
  return clip_->duration();
}

void CompetenceDesigner::commit(Competence next) {
  if (next.motion.empty()) throw Error("competence designer: load a motion first");
  next.validate("competence designer");
  const double len = motionLength() + 1e-6;
  for (const Period& p : next.periods)
    if (p.start > len) throw Error("competence designer: period '" + p.name + "' starts after the motion's end");
  for (const ContactArg& a : next.contacts)
    for (const ContactPoint& q : a.points)
      if (q.time > len) throw Error("competence designer: a contact point of '" + a.name + "' is after the motion's end");
  comp_ = std::move(next);
}

void CompetenceDesigner::addPeriod(const std::string& name, double start) {
  Competence n = comp_;
  if (n.periodIndex(name) >= 0) throw Error("competence designer: period '" + name + "' exists already");
  Period p;
  p.name = name;
  p.start = start;
  auto it = std::upper_bound(n.periods.begin(), n.periods.end(), start, [](double s, const Period& q) { return s < q.start; });
  n.periods.insert(it, std::move(p));
  commit(std::move(n));
}

void CompetenceDesigner::renamePeriod(const std::string& from, const std::string& to) {
  Competence n = comp_;
  const int i = n.periodIndex(from);
  if (i < 0) throw Error("competence designer: no period '" + from + "'");
  if (from != to && n.periodIndex(to) >= 0) throw Error("competence designer: period '" + to + "' exists already");
  n.periods[static_cast<size_t>(i)].name = to;
  commit(std::move(n));
}

void CompetenceDesigner::movePeriod(const std::string& name, double start) {
  Competence n = comp_;
  const int i = n.periodIndex(name);
  if (i < 0) throw Error("competence designer: no period '" + name + "'");
  n.periods[static_cast<size_t>(i)].start = start;
  std::stable_sort(n.periods.begin(), n.periods.end(), [](const Period& a, const Period& b) { return a.start < b.start; });
  commit(std::move(n));
}

void CompetenceDesigner::removePeriod(const std::string& name) {
  Competence n = comp_;
  const int i = n.periodIndex(name);
  if (i < 0) throw Error("competence designer: no period '" + name + "'");
  n.periods.erase(n.periods.begin() + i);
  commit(std::move(n));
}

void CompetenceDesigner::addContact(const std::string& name, const glm::vec3& placeholder) {
  Competence n = comp_;
  if (n.findContact(name)) throw Error("competence designer: contact '" + name + "' exists already");
  ContactArg a;
  a.name = name;
  a.position = placeholder;
  n.contacts.push_back(std::move(a));
  commit(std::move(n));
}

void CompetenceDesigner::moveContact(const std::string& name, const glm::vec3& placeholder) {
  Competence n = comp_;
  const int i = n.contactIndex(name);
  if (i < 0) throw Error("competence designer: no contact '" + name + "'");
  ContactArg& a = n.contacts[static_cast<size_t>(i)];
  // The points keep touching the effector where they did: their offsets follow the place-holder.
  for (ContactPoint& q : a.points) q.offset += placeholder - a.position;
  a.position = placeholder;
  commit(std::move(n));
}

void CompetenceDesigner::renameContact(const std::string& from, const std::string& to) {
  Competence n = comp_;
  const int i = n.contactIndex(from);
  if (i < 0) throw Error("competence designer: no contact '" + from + "'");
  if (from != to && n.findContact(to)) throw Error("competence designer: contact '" + to + "' exists already");
  n.contacts[static_cast<size_t>(i)].name = to;
  for (Period& p : n.periods) {
    auto it = p.contactParams.find(from);
    if (it == p.contactParams.end()) continue;
    auto m = std::move(it->second);
    p.contactParams.erase(it);
    p.contactParams[to] = std::move(m);
  }
  commit(std::move(n));
}

void CompetenceDesigner::removeContact(const std::string& name) {
  Competence n = comp_;
  const int i = n.contactIndex(name);
  if (i < 0) throw Error("competence designer: no contact '" + name + "'");
  n.contacts.erase(n.contacts.begin() + i);
  for (Period& p : n.periods) p.contactParams.erase(name);
  commit(std::move(n));
}

void CompetenceDesigner::setHoldEffector(const std::string& contact, EndEffector e) {
  Competence n = comp_;
  const int i = n.contactIndex(contact);
  if (i < 0) throw Error("competence designer: no contact '" + contact + "'");
  n.contacts[static_cast<size_t>(i)].holdEffector = e;
  commit(std::move(n));
}

size_t CompetenceDesigner::addContactPoint(const std::string& contact, EndEffector effector, double time, double radius,
                                           Falloff falloff, bool window) {
  if (!clip_) throw Error("competence designer: load a motion first");
  if (!(time >= 0 && time <= motionLength() + 1e-6)) throw Error("competence designer: contact point time outside the motion");
  Competence n = comp_;
  const int i = n.contactIndex(contact);
  if (i < 0) throw Error("competence designer: no contact '" + contact + "'");
  ContactArg& a = n.contacts[static_cast<size_t>(i)];
  ContactPoint q;
  q.effector = effector;
  q.time = time;
  q.radius = radius;
  q.falloff = falloff;
  q.window = window;
  MotionAdapter ad(clip_, Competence{});
  q.offset = a.position - ad.effector(effector, time);
  a.points.push_back(q);
  const size_t idx = a.points.size() - 1;
  commit(std::move(n));
  return idx;
}

void CompetenceDesigner::removeContactPoint(const std::string& contact, size_t index) {
  Competence n = comp_;
  const int i = n.contactIndex(contact);
  if (i < 0) throw Error("competence designer: no contact '" + contact + "'");
  auto& pts = n.contacts[static_cast<size_t>(i)].points;
  if (index >= pts.size()) throw Error("competence designer: contact '" + contact + "' has no point " + std::to_string(index));
  pts.erase(pts.begin() + static_cast<std::ptrdiff_t>(index));
  commit(std::move(n));
}

void CompetenceDesigner::setParam(const std::string& period, const std::string& param, const ParamConstraint& c,
                                  const std::string& contact) {
  Competence n = comp_;
  const int i = n.periodIndex(period);
  if (i < 0) throw Error("competence designer: no period '" + period + "'");
  const CompetenceParamSpec* s = findCompetenceParam(param);
  if (!s) throw Error("competence designer: no parameter '" + param + "'");
  Period& p = n.periods[static_cast<size_t>(i)];
  const bool empty = !c.min && !c.max && !c.standard && !c.fixed;
  if (s->perContact) {
    if (!n.findContact(contact)) throw Error("competence designer: '" + param + "' is per contact; no contact '" + contact + "'");
    if (empty) {
      p.contactParams[contact].erase(param);
      if (p.contactParams[contact].empty()) p.contactParams.erase(contact);
    } else {
      p.contactParams[contact][param] = c;
    }
  } else {
    if (!contact.empty()) throw Error("competence designer: '" + param + "' is per period, not per contact");
    if (empty) p.params.erase(param);
    else p.params[param] = c;
  }
  commit(std::move(n));
}

void CompetenceDesigner::setParamAll(const std::string& param, const ParamConstraint& c, const std::string& contact) {
  CompetenceDesigner copy = *this;
  for (const Period& p : comp_.periods) copy.setParam(p.name, param, c, contact);
  comp_ = std::move(copy.comp_);
}

void CompetenceDesigner::save(const std::string& path) const {
  if (comp_.motion.empty()) throw Error(path + ": load a motion before saving");
  saveCompetence(comp_, path);
}

MotionAdapter CompetenceDesigner::adapter() const {
  if (!clip_) throw Error("competence designer: no motion loaded");
  return MotionAdapter(clip_, comp_);
}

}  // namespace gp
