#include "agents/competence/user_params.h"

#include <algorithm>
#include <cmath>

#include "comms/error.h"

namespace gp {

namespace {

std::string paramList(bool perContact) {
  std::string s;
  for (const CompetenceParamSpec& p : competenceParams())
    if (p.perContact == perContact) s += (s.empty() ? "" : ", ") + std::string(p.name);
  return s;
}

}  // namespace

UserParams::UserParams(const Competence& c, const CompetenceInvocationDesc& d, const std::string& where, const std::string& file)
    : periods_(c.periods.size()), contacts_(c.contacts.size()), slots_(std::max<size_t>(1, c.contacts.size())) {
  const auto specs = competenceParams();
  const std::string comp = "the competence " + file;
  auto periodOf = [&](const std::string& name, const std::string& path) {
    const int k = c.periodIndex(name);
    if (k < 0) throw Error(path + ": " + comp + " has no period '" + name + "'");
    return k;
  };
  auto specOf = [&](const std::string& name, const std::string& path, bool perContact) {
    const CompetenceParamSpec* s = findCompetenceParam(name);
    if (!s) throw Error(path + ": " + comp + " has no parameter '" + name + "' (" + (perContact ? "per contact: " : "per period: ") + paramList(perContact) + ")");
    if (s->perContact != perContact)
      throw Error(path + ": '" + name + "' is " + (s->perContact ? "a per-contact parameter: give it under contact_params.PERIOD.CONTACT" : "not per contact: give it under params.PERIOD"));
    return static_cast<size_t>(s - specs.data());
  };
  // Checked first, so nothing is tabled for an invocation with a bad name.
  for (const auto& [period, values] : d.params) {
    const std::string pp = where + ".params." + period;
    periodOf(period, pp);
    for (const auto& [name, v] : values) specOf(name, pp + "." + name, false);
  }
  for (const auto& [period, perContact] : d.contactParams) {
    const std::string pp = where + ".contact_params." + period;
    periodOf(period, pp);
    for (const auto& [contact, values] : perContact) {
      const std::string cp = pp + "." + contact;
      if (c.contactIndex(contact) < 0) throw Error(cp + ": " + comp + " has no contact '" + contact + "'");
      for (const auto& [name, v] : values) specOf(name, cp + "." + name, true);
    }
  }
  for (const ContactArg& a : c.contacts) contactNames_.push_back(a.name);
  values_.assign(periods_ * specs.size() * slots_, 0.0);
  for (size_t k = 0; k < periods_; ++k) {
    const std::string& pname = c.periods[k].name;
    const auto up = d.params.find(pname);
    const auto ucp = d.contactParams.find(pname);
    for (size_t s = 0; s < specs.size(); ++s) {
      const CompetenceParamSpec& spec = specs[s];
      for (size_t i = 0; i < (spec.perContact ? contacts_ : 1); ++i) {
        const std::string contact = spec.perContact ? c.contacts[i].name : std::string();
        const ParamConstraint con = c.constraint(static_cast<int>(k), spec.name, contact);
        double v = con.startValue(spec.def);
        const std::map<std::string, double>* given = nullptr;
        if (!spec.perContact && up != d.params.end()) given = &up->second;
        if (spec.perContact && ucp != d.contactParams.end()) {
          const auto it = ucp->second.find(contact);
          if (it != ucp->second.end()) given = &it->second;
        }
        if (given) {
          const auto it = given->find(spec.name);
          // The user's value: inside the parameter's own range, then the designer's.
          if (it != given->end() && std::isfinite(it->second)) v = con.clampUser(std::clamp(it->second, spec.min, spec.max));
        }
        if (spec.integer) v = std::round(v);
        values_[(k * specs.size() + s) * slots_ + i] = v;
      }
    }
  }
}

double UserParams::value(int period, size_t param, size_t contact) const {
  const auto specs = competenceParams();
  if (param >= specs.size()) throw Error("UserParams: parameter index out of range");
  if (period < 0 || static_cast<size_t>(period) >= periods_) return specs[param].def;
  const size_t slot = specs[param].perContact ? contact : 0;
  if (slot >= slots_) throw Error("UserParams: contact index out of range");
  return values_[(static_cast<size_t>(period) * specs.size() + param) * slots_ + slot];
}

double UserParams::value(int period, std::string_view param, std::string_view contact) const {
  const CompetenceParamSpec* s = findCompetenceParam(param);
  if (!s) throw Error("no competence parameter '" + std::string(param) + "'");
  size_t i = 0;
  if (s->perContact) {
    const auto it = std::find(contactNames_.begin(), contactNames_.end(), contact);
    if (it == contactNames_.end()) throw Error("the competence has no contact '" + std::string(contact) + "'");
    i = static_cast<size_t>(it - contactNames_.begin());
  }
  return value(period, static_cast<size_t>(s - competenceParams().data()), i);
}

}  // namespace gp
