#include "agents/competence/competence.h"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <unistd.h>

#include "comms/error.h"

namespace gp {

namespace {

using nlohmann::json;

constexpr const char* kFormat = "geppetto-competence/1";

// The parameter table. Defaults are this project's choices (the thesis gives no numbers): nothing
// happens unless the designer asks for it, and the minimum distance is very low (5.8.1: competences
// look at things close to the actor).
constexpr CompetenceParamSpec kParams[] = {
    {"head_still", "eye", false, true, "", 0, 1, 0, "1: the attention manager keeps the head still in this period (only the eyes move)"},
    {"face_forward", "eye", false, true, "", 0, 1, 0, "1: the head first turns to face forward, then is kept still"},
    {"look", "eye", true, false, "1", 0, 1, 0, "probability of an immediate look at the contact when the period starts"},
    {"monitor_start", "eye", true, false, "1", 0, 1, 0, "probability of starting to monitor the contact when the period starts"},
    {"monitor_stop", "eye", true, false, "1", 0, 1, 0, "probability of stopping monitoring the contact when the period starts"},
    {"monitor_interval", "eye", true, false, "s", 0.1, 60, 2, "time between monitor looks at the contact"},
    {"glance", "eye", true, true, "", -1, 1, -1, "looks at the contact: -1 the attention manager chooses, 0 gaze, 1 glance"},
    {"move_eyes", "eye", true, true, "", -1, 1, -1, "looks at the contact: -1 the attention manager chooses, 0 attention only, 1 move the eyes"},
    {"min_distance", "eye", true, false, "m", -10, 10, -10, "requests for the contact are rejected nearer than this along the actor's forward"},
    {"hold", "handle", true, true, "", 0, 1, 0, "1: the contact's object is held by its end effector in this period"},
};

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}
std::string at(const std::string& p, size_t i) { return p + "[" + std::to_string(i) + "]"; }
std::string dot(const std::string& p, const std::string& k) { return p.empty() ? k : p + "." + k; }

struct Ctx {
  std::string file;
  [[noreturn]] void fail(const std::string& path, const std::string& why) const {
    throw Error(file + ": " + (path.empty() ? std::string("(top level)") : path) + ": " + why);
  }
};

void onlyKeys(const Ctx& c, const json& j, const std::string& path, std::initializer_list<const char*> allowed) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool ok = false;
    for (const char* a : allowed) ok = ok || it.key() == a;
    if (!ok) c.fail(dot(path, it.key()), "unknown key");
  }
}
const json& need(const Ctx& c, const json& j, const std::string& path, const char* key) {
  if (!j.contains(key)) c.fail(dot(path, key), "missing");
  return j.at(key);
}
double number(const Ctx& c, const json& j, const std::string& path, double lo, double hi) {
  if (!j.is_number()) c.fail(path, "expected a number, got " + j.dump());
  const double v = j.get<double>();
  if (!std::isfinite(v) || v < lo || v > hi)
    c.fail(path, j.dump() + " is outside [" + fmt(lo) + ", " + fmt(hi) + "]");
  return v;
}
std::string text(const Ctx& c, const json& j, const std::string& path, size_t maxLen) {
  if (!j.is_string()) c.fail(path, "expected a string, got " + j.dump());
  const std::string s = j.get<std::string>();
  if (s.size() > maxLen) c.fail(path, "longer than the limit of " + std::to_string(maxLen) + " bytes");
  return s;
}
void checkName(const Ctx& c, const std::string& s, const std::string& path) {
  if (s.empty()) c.fail(path, "a name may not be empty");
  if (s.size() > CompetenceLimits::maxNameLength)
    c.fail(path, "longer than the limit max_name_length = " + std::to_string(CompetenceLimits::maxNameLength));
  for (char ch : s)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-'))
      c.fail(path, "'" + s + "': names use letters, digits, '_' and '-' only");
}
glm::vec3 vec3(const Ctx& c, const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 3) c.fail(path, "expected an array of 3 numbers (m)");
  glm::vec3 v;
  for (int i = 0; i < 3; ++i)
    v[i] = static_cast<float>(number(c, j[static_cast<size_t>(i)], at(path, static_cast<size_t>(i)), -CompetenceLimits::maxCoordinate,
                                     CompetenceLimits::maxCoordinate));
  return v;
}

void checkConstraint(const Ctx& c, const ParamConstraint& k, const CompetenceParamSpec& s, const std::string& path) {
  auto inRange = [&](const std::optional<double>& v, const char* key) {
    if (!v) return;
    if (!std::isfinite(*v) || *v < s.min || *v > s.max)
      c.fail(dot(path, key), fmt(*v) + " is outside the parameter's range [" + fmt(s.min) + ", " + fmt(s.max) + "]");
    if (s.integer && *v != std::floor(*v)) c.fail(dot(path, key), fmt(*v) + " must be a whole number");
  };
  inRange(k.min, "min");
  inRange(k.max, "max");
  inRange(k.standard, "standard");
  inRange(k.fixed, "fixed");
  if (k.fixed && (k.min || k.max || k.standard)) c.fail(path, "a fixed value excludes min, max and standard");
  if (k.min && k.max && *k.min > *k.max) c.fail(path, "min " + fmt(*k.min) + " > max " + fmt(*k.max));
  if (k.standard && k.min && *k.standard < *k.min) c.fail(path, "standard " + fmt(*k.standard) + " < min " + fmt(*k.min));
  if (k.standard && k.max && *k.standard > *k.max) c.fail(path, "standard " + fmt(*k.standard) + " > max " + fmt(*k.max));
}

ParamConstraint parseConstraint(const Ctx& c, const json& j, const CompetenceParamSpec& s, const std::string& path) {
  if (!j.is_object()) c.fail(path, "expected an object with min, max, standard or fixed");
  onlyKeys(c, j, path, {"min", "max", "standard", "fixed"});
  ParamConstraint k;
  auto get = [&](const char* key, std::optional<double>& out) {
    if (j.contains(key)) out = number(c, j.at(key), dot(path, key), s.min, s.max);
  };
  get("min", k.min);
  get("max", k.max);
  get("standard", k.standard);
  get("fixed", k.fixed);
  checkConstraint(c, k, s, path);
  return k;
}

// A float written with its shortest decimal form (0.36f as 0.36, not 0.36000001430511475), which
// reads back as the same float: saving is exact and hand-written files stay as they were typed.
json floatJson(float f) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, f);
  return json(std::strtod(std::string(buf, r.ptr).c_str(), nullptr));
}
json vecJson(const glm::vec3& v) { return json::array({floatJson(v.x), floatJson(v.y), floatJson(v.z)}); }

json constraintJson(const ParamConstraint& k) {
  json j = json::object();
  if (k.min) j["min"] = *k.min;
  if (k.max) j["max"] = *k.max;
  if (k.standard) j["standard"] = *k.standard;
  if (k.fixed) j["fixed"] = *k.fixed;
  return j;
}

// Depth and string length bounded before the DOM exists (what parsing allocates).
void prescan(std::string_view text, const std::string& file) {
  int depth = 0, line = 1;
  for (size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (ch == '\n') ++line;
    else if (ch == '{' || ch == '[') {
      if (++depth > CompetenceLimits::maxNestingDepth)
        throw Error(file + ": line " + std::to_string(line) + ": nesting deeper than the limit max_nesting_depth = " +
                    std::to_string(CompetenceLimits::maxNestingDepth));
    } else if (ch == '}' || ch == ']') --depth;
    else if (ch == '"') {
      size_t j = i + 1;
      while (j < text.size() && text[j] != '"' && text[j] != '\n') j += (text[j] == '\\') ? 2 : 1;
      if (std::min(j, text.size()) - (i + 1) > CompetenceLimits::maxStringLength)
        throw Error(file + ": line " + std::to_string(line) + ": a string longer than the limit max_string_length = " +
                    std::to_string(CompetenceLimits::maxStringLength));
      i = std::min(j, text.size());
    }
  }
}

}  // namespace

const char* falloffName(Falloff f) {
  switch (f) {
    case Falloff::Linear: return "linear";
    case Falloff::Smoothstep: return "smoothstep";
    case Falloff::Gaussian: return "gaussian";
  }
  return "linear";
}
std::optional<Falloff> falloffFromName(std::string_view s) {
  if (s == "linear") return Falloff::Linear;
  if (s == "smoothstep") return Falloff::Smoothstep;
  if (s == "gaussian") return Falloff::Gaussian;
  return std::nullopt;
}
double falloffWeight(Falloff f, double d, double r) {
  if (!(r > 0)) return 0;
  const double x = d / r;
  if (!(x < 1)) return 0;
  if (x <= 0) return 1;
  switch (f) {
    case Falloff::Linear: return 1 - x;
    case Falloff::Smoothstep: return 1 - x * x * (3 - 2 * x);
    case Falloff::Gaussian: {
      // exp(-4.5 x^2) is 0.011 at x = 1; rescaled so the weight is exactly 0 there (no jump).
      const double e1 = std::exp(-4.5);
      return (std::exp(-4.5 * x * x) - e1) / (1 - e1);
    }
  }
  return 0;
}

const char* effectorName(EndEffector e) {
  switch (e) {
    case EndEffector::LeftHand: return "left_hand";
    case EndEffector::RightHand: return "right_hand";
    case EndEffector::LeftFoot: return "left_foot";
    case EndEffector::RightFoot: return "right_foot";
    case EndEffector::Head: return "head";
    case EndEffector::Pelvis: return "pelvis";
  }
  return "left_hand";
}
std::optional<EndEffector> effectorFromName(std::string_view s) {
  if (s == "left_hand") return EndEffector::LeftHand;
  if (s == "right_hand") return EndEffector::RightHand;
  if (s == "left_foot") return EndEffector::LeftFoot;
  if (s == "right_foot") return EndEffector::RightFoot;
  return std::nullopt;  // head and pelvis have no IK chain to adapt them with
}

double ParamConstraint::startValue(double def) const {
  if (fixed) return *fixed;
  if (standard) return *standard;
  double v = def;
  if (min) v = std::max(v, *min);
  if (max) v = std::min(v, *max);
  return v;
}
double ParamConstraint::clampUser(double v) const {
  if (fixed) return *fixed;
  if (!std::isfinite(v)) return startValue(v);
  if (min) v = std::max(v, *min);
  if (max) v = std::min(v, *max);
  return v;
}

std::span<const CompetenceParamSpec> competenceParams() { return kParams; }
const CompetenceParamSpec* findCompetenceParam(std::string_view name) {
  for (const auto& p : kParams)
    if (name == p.name) return &p;
  return nullptr;
}

EndEffector ContactArg::handleEffector() const {
  if (holdEffector) return *holdEffector;
  if (!points.empty()) return points.front().effector;
  return EndEffector::LeftHand;
}

const ContactArg* Competence::findContact(std::string_view n) const {
  for (const auto& c : contacts)
    if (c.name == n) return &c;
  return nullptr;
}
int Competence::contactIndex(std::string_view n) const {
  for (size_t i = 0; i < contacts.size(); ++i)
    if (contacts[i].name == n) return static_cast<int>(i);
  return -1;
}
int Competence::periodIndex(std::string_view n) const {
  for (size_t i = 0; i < periods.size(); ++i)
    if (periods[i].name == n) return static_cast<int>(i);
  return -1;
}
int Competence::periodAt(double t) const {
  int k = -1;
  for (size_t i = 0; i < periods.size(); ++i)
    if (periods[i].start <= t) k = static_cast<int>(i);
  return k;
}

ParamConstraint Competence::constraint(int period, std::string_view param, std::string_view contact) const {
  const CompetenceParamSpec* s = findCompetenceParam(param);
  if (!s) throw Error("competence '" + name + "': no parameter '" + std::string(param) + "'");
  if (period < 0 || static_cast<size_t>(period) >= periods.size()) return {};
  const Period& p = periods[static_cast<size_t>(period)];
  if (!s->perContact) {
    auto it = p.params.find(std::string(param));
    return it == p.params.end() ? ParamConstraint{} : it->second;
  }
  auto c = p.contactParams.find(std::string(contact));
  if (c == p.contactParams.end()) return {};
  auto it = c->second.find(std::string(param));
  return it == c->second.end() ? ParamConstraint{} : it->second;
}

double Competence::value(int period, std::string_view param, std::string_view contact) const {
  return constraint(period, param, contact).startValue(findCompetenceParam(param)->def);
}

void Competence::validate(const std::string& where) const {
  const Ctx c{where};
  if (motion.empty()) c.fail("motion", "a competence needs a motion file");
  if (motion.size() > CompetenceLimits::maxStringLength) c.fail("motion", "longer than the limit");
  if (name.size() > CompetenceLimits::maxStringLength) c.fail("name", "longer than the limit");
  if (contacts.size() > CompetenceLimits::maxContacts) c.fail("contacts", "more than the limit max_contacts = " + std::to_string(CompetenceLimits::maxContacts));
  if (periods.size() > CompetenceLimits::maxPeriods) c.fail("periods", "more than the limit max_periods = " + std::to_string(CompetenceLimits::maxPeriods));
  std::set<std::string> names;
  for (size_t i = 0; i < contacts.size(); ++i) {
    const ContactArg& a = contacts[i];
    const std::string p = at("contacts", i);
    checkName(c, a.name, p + ".name");
    if (!names.insert(a.name).second) c.fail(p + ".name", "contact '" + a.name + "' is declared twice");
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(a.position[k]) || std::fabs(a.position[k]) > CompetenceLimits::maxCoordinate) c.fail(p + ".position", "outside the coordinate limit");
    if (a.points.size() > CompetenceLimits::maxPointsPerContact) c.fail(p + ".points", "more than the limit max_points_per_contact");
    for (size_t j = 0; j < a.points.size(); ++j) {
      const ContactPoint& q = a.points[j];
      const std::string pp = at(p + ".points", j);
      if (!effectorFromName(effectorName(q.effector))) c.fail(pp + ".effector", "only hands and feet can make contact");
      if (!(q.time >= 0 && q.time <= CompetenceLimits::maxTime)) c.fail(pp + ".time", "outside [0, 3600] s");
      if (!(q.radius > 0 && q.radius <= 10)) c.fail(pp + ".radius", "outside (0, 10] m");
      for (int k = 0; k < 3; ++k)
        if (!std::isfinite(q.offset[k]) || std::fabs(q.offset[k]) > 10) c.fail(pp + ".offset", "outside [-10, 10] m");
    }
    if (a.holdEffector && !effectorFromName(effectorName(*a.holdEffector))) c.fail(p + ".hold_effector", "only hands and feet hold objects");
  }
  std::set<std::string> pnames;
  for (size_t i = 0; i < periods.size(); ++i) {
    const Period& q = periods[i];
    const std::string p = at("periods", i);
    checkName(c, q.name, p + ".name");
    if (!pnames.insert(q.name).second) c.fail(p + ".name", "period '" + q.name + "' is declared twice");
    if (!(q.start >= 0 && q.start <= CompetenceLimits::maxTime)) c.fail(p + ".start", "outside [0, 3600] s");
    if (i > 0 && !(q.start > periods[i - 1].start)) c.fail(p + ".start", "periods must start in strictly increasing order");
    for (const auto& [n, k] : q.params) {
      const CompetenceParamSpec* s = findCompetenceParam(n);
      if (!s) c.fail(p + ".params." + n, "unknown parameter");
      if (s->perContact) c.fail(p + ".params." + n, "a per-contact parameter: give it under \"contacts\"");
      checkConstraint(c, k, *s, p + ".params." + n);
    }
    for (const auto& [cn, m] : q.contactParams) {
      if (!names.count(cn)) c.fail(p + ".contacts." + cn, "no contact of that name");
      for (const auto& [n, k] : m) {
        const CompetenceParamSpec* s = findCompetenceParam(n);
        if (!s) c.fail(p + ".contacts." + cn + "." + n, "unknown parameter");
        if (!s->perContact) c.fail(p + ".contacts." + cn + "." + n, "a per-period parameter: give it under \"params\"");
        checkConstraint(c, k, *s, p + ".contacts." + cn + "." + n);
      }
    }
  }
}

Competence parseCompetence(const json& doc, const std::string& file) {
  const Ctx c{file};
  if (!doc.is_object()) c.fail("", "expected a JSON object");
  onlyKeys(c, doc, "", {"format", "name", "motion", "rig", "contacts", "periods"});
  const std::string fmt = text(c, need(c, doc, "", "format"), "format", 64);
  if (fmt != kFormat) c.fail("format", "'" + fmt + "' is not " + kFormat);
  Competence out;
  if (doc.contains("name")) out.name = text(c, doc.at("name"), "name", CompetenceLimits::maxStringLength);
  out.motion = text(c, need(c, doc, "", "motion"), "motion", CompetenceLimits::maxStringLength);
  if (doc.contains("rig")) out.rig = text(c, doc.at("rig"), "rig", CompetenceLimits::maxNameLength);
  if (doc.contains("contacts")) {
    const json& cs = doc.at("contacts");
    if (!cs.is_array()) c.fail("contacts", "expected an array");
    if (cs.size() > CompetenceLimits::maxContacts)
      c.fail("contacts", std::to_string(cs.size()) + " contacts: more than the limit max_contacts = " + std::to_string(CompetenceLimits::maxContacts));
    out.contacts.reserve(cs.size());
    for (size_t i = 0; i < cs.size(); ++i) {
      const std::string p = at("contacts", i);
      const json& j = cs[i];
      if (!j.is_object()) c.fail(p, "expected an object");
      onlyKeys(c, j, p, {"name", "position", "points", "hold_effector"});
      ContactArg a;
      a.name = text(c, need(c, j, p, "name"), p + ".name", CompetenceLimits::maxStringLength);
      checkName(c, a.name, p + ".name");
      a.position = vec3(c, need(c, j, p, "position"), p + ".position");
      if (j.contains("hold_effector")) {
        const std::string e = text(c, j.at("hold_effector"), p + ".hold_effector", 64);
        a.holdEffector = effectorFromName(e);
        if (!a.holdEffector) c.fail(p + ".hold_effector", "'" + e + "' is not left_hand, right_hand, left_foot or right_foot");
      }
      if (j.contains("points")) {
        const json& ps = j.at("points");
        if (!ps.is_array()) c.fail(p + ".points", "expected an array");
        if (ps.size() > CompetenceLimits::maxPointsPerContact)
          c.fail(p + ".points", "more than the limit max_points_per_contact = " + std::to_string(CompetenceLimits::maxPointsPerContact));
        a.points.reserve(ps.size());
        for (size_t k = 0; k < ps.size(); ++k) {
          const std::string pp = at(p + ".points", k);
          const json& q = ps[k];
          if (!q.is_object()) c.fail(pp, "expected an object");
          onlyKeys(c, q, pp, {"effector", "time", "offset", "radius", "falloff", "window"});
          ContactPoint cp;
          const std::string e = text(c, need(c, q, pp, "effector"), pp + ".effector", 64);
          const auto eff = effectorFromName(e);
          if (!eff) c.fail(pp + ".effector", "'" + e + "' is not left_hand, right_hand, left_foot or right_foot");
          cp.effector = *eff;
          cp.time = number(c, need(c, q, pp, "time"), pp + ".time", 0, CompetenceLimits::maxTime);
          if (q.contains("offset")) {
            cp.offset = vec3(c, q.at("offset"), pp + ".offset");
            for (int m = 0; m < 3; ++m)
              if (std::fabs(cp.offset[m]) > 10) c.fail(pp + ".offset", "outside [-10, 10] m");
          }
          if (q.contains("radius")) {
            cp.radius = number(c, q.at("radius"), pp + ".radius", 0, 10);
            if (!(cp.radius > 0)) c.fail(pp + ".radius", "must be > 0 m");
          }
          if (q.contains("falloff")) {
            const std::string f = text(c, q.at("falloff"), pp + ".falloff", 64);
            const auto ff = falloffFromName(f);
            if (!ff) c.fail(pp + ".falloff", "'" + f + "' is not linear, smoothstep or gaussian");
            cp.falloff = *ff;
          }
          if (q.contains("window")) {
            if (!q.at("window").is_boolean()) c.fail(pp + ".window", "expected true or false");
            cp.window = q.at("window").get<bool>();
          }
          a.points.push_back(cp);
        }
      }
      for (const auto& b : out.contacts)
        if (b.name == a.name) c.fail(p + ".name", "contact '" + a.name + "' is declared twice");
      out.contacts.push_back(std::move(a));
    }
  }
  if (doc.contains("periods")) {
    const json& ps = doc.at("periods");
    if (!ps.is_array()) c.fail("periods", "expected an array");
    if (ps.size() > CompetenceLimits::maxPeriods)
      c.fail("periods", std::to_string(ps.size()) + " periods: more than the limit max_periods = " + std::to_string(CompetenceLimits::maxPeriods));
    out.periods.reserve(ps.size());
    for (size_t i = 0; i < ps.size(); ++i) {
      const std::string p = at("periods", i);
      const json& j = ps[i];
      if (!j.is_object()) c.fail(p, "expected an object");
      onlyKeys(c, j, p, {"name", "start", "params", "contacts"});
      Period q;
      q.name = text(c, need(c, j, p, "name"), p + ".name", CompetenceLimits::maxStringLength);
      checkName(c, q.name, p + ".name");
      q.start = number(c, need(c, j, p, "start"), p + ".start", 0, CompetenceLimits::maxTime);
      if (j.contains("params")) {
        const json& m = j.at("params");
        if (!m.is_object()) c.fail(p + ".params", "expected an object of parameter -> constraint");
        for (auto it = m.begin(); it != m.end(); ++it) {
          const std::string pp = p + ".params." + it.key();
          const CompetenceParamSpec* s = findCompetenceParam(it.key());
          if (!s) c.fail(pp, "unknown parameter");
          if (s->perContact) c.fail(pp, "a per-contact parameter: give it under \"contacts\"");
          q.params[it.key()] = parseConstraint(c, it.value(), *s, pp);
        }
      }
      if (j.contains("contacts")) {
        const json& m = j.at("contacts");
        if (!m.is_object()) c.fail(p + ".contacts", "expected an object of contact -> parameters");
        for (auto it = m.begin(); it != m.end(); ++it) {
          const std::string cp = p + ".contacts." + it.key();
          if (!out.findContact(it.key())) c.fail(cp, "no contact of that name");
          if (!it.value().is_object()) c.fail(cp, "expected an object of parameter -> constraint");
          auto& dst = q.contactParams[it.key()];
          for (auto jt = it.value().begin(); jt != it.value().end(); ++jt) {
            const std::string pp = cp + "." + jt.key();
            const CompetenceParamSpec* s = findCompetenceParam(jt.key());
            if (!s) c.fail(pp, "unknown parameter");
            if (!s->perContact) c.fail(pp, "a per-period parameter: give it under \"params\"");
            dst[jt.key()] = parseConstraint(c, jt.value(), *s, pp);
          }
        }
      }
      out.periods.push_back(std::move(q));
    }
  }
  out.validate(file);  // order, duplicates (everything else was checked on the way)
  return out;
}

Competence parseCompetenceText(std::string_view t, const std::string& file) {
  if (t.size() > CompetenceLimits::maxFileBytes)
    throw Error(file + ": " + std::to_string(t.size()) + " bytes is more than the limit max_file_bytes = " +
                std::to_string(CompetenceLimits::maxFileBytes));
  prescan(t, file);
  json doc;
  try {
    doc = json::parse(t.begin(), t.end());
  } catch (const json::parse_error& e) {
    // The byte offset to a line and column.
    size_t line = 1, col = 1;
    for (size_t i = 0; i + 1 < e.byte && i < t.size(); ++i) {
      if (t[i] == '\n') ++line, col = 1;
      else ++col;
    }
    std::string why = e.what();
    if (auto k = why.find("syntax error"); k != std::string::npos) why = why.substr(k);
    throw Error(file + ": line " + std::to_string(line) + ", column " + std::to_string(col) + ": " + why);
  } catch (const json::exception& e) {
    // Not a syntax error but a value the parser cannot hold (a number beyond double's range).
    throw Error(file + ": not valid JSON (" + e.what() + ")");
  }
  return parseCompetence(doc, file);
}

Competence loadCompetence(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw Error(path + ": cannot read the file (" + ec.message() + ")");
  if (size > CompetenceLimits::maxFileBytes)
    throw Error(path + ": " + std::to_string(size) + " bytes is more than the limit max_file_bytes = " +
                std::to_string(CompetenceLimits::maxFileBytes));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the file");
  std::string t(static_cast<size_t>(size), '\0');
  in.read(t.data(), static_cast<std::streamsize>(size));
  if (static_cast<uint64_t>(in.gcount()) != size) throw Error(path + ": short read");
  return parseCompetenceText(t, path);
}

json competenceToJson(const Competence& c) {
  json j;
  j["format"] = kFormat;
  if (!c.name.empty()) j["name"] = c.name;
  j["motion"] = c.motion;
  if (!c.rig.empty()) j["rig"] = c.rig;
  json cs = json::array();
  for (const ContactArg& a : c.contacts) {
    json o;
    o["name"] = a.name;
    o["position"] = vecJson(a.position);
    if (a.holdEffector) o["hold_effector"] = effectorName(*a.holdEffector);
    json ps = json::array();
    for (const ContactPoint& p : a.points) {
      ps.push_back(json{{"effector", effectorName(p.effector)},
                        {"time", p.time},
                        {"offset", vecJson(p.offset)},
                        {"radius", p.radius},
                        {"falloff", falloffName(p.falloff)},
                        {"window", p.window}});
    }
    o["points"] = ps;
    cs.push_back(o);
  }
  j["contacts"] = cs;
  json ps = json::array();
  for (const Period& p : c.periods) {
    json o;
    o["name"] = p.name;
    o["start"] = p.start;
    if (!p.params.empty()) {
      json m = json::object();
      for (const auto& [n, k] : p.params) m[n] = constraintJson(k);
      o["params"] = m;
    }
    if (!p.contactParams.empty()) {
      json m = json::object();
      for (const auto& [cn, km] : p.contactParams) {
        json mm = json::object();
        for (const auto& [n, k] : km) mm[n] = constraintJson(k);
        m[cn] = mm;
      }
      o["contacts"] = m;
    }
    ps.push_back(o);
  }
  j["periods"] = ps;
  return j;
}

void saveCompetence(const Competence& c, const std::string& path) {
  c.validate(path);
  const std::string t = competenceToJson(c).dump(2) + "\n";
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path tmp = target.parent_path() / (target.filename().string() + ".tmp" + std::to_string(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path + ": cannot write the temporary file " + tmp.string() + " (the old file is untouched)");
    out.write(t.data(), static_cast<std::streamsize>(t.size()));
    out.flush();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw Error(path + ": writing failed (the old file is untouched)");
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error(path + ": cannot replace the file (" + ec.message() + "; the old file is untouched)");
  }
}

std::string resolveCompetenceMotion(const std::string& competencePath, const std::string& motion) {
  namespace fs = std::filesystem;
  const fs::path m(motion);
  if (m.is_absolute()) return motion;
  const fs::path local = fs::path(competencePath).parent_path() / m;
  std::error_code ec;
  if (fs::exists(local, ec)) return local.lexically_normal().string();
#ifdef GEPPETTO_SOURCE_DIR
  const fs::path repo = fs::path(GEPPETTO_SOURCE_DIR) / m;
  if (fs::exists(repo, ec)) return repo.string();
#endif
  return local.lexically_normal().string();
}

}  // namespace gp
