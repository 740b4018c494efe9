#pragma once
// UserParams: the secondary-action parameter values one competence invocation runs with (thesis
// 5.7): the animator's slider values from the scene (CompetenceInvocationDesc::params and
// ::contactParams), each kept inside the designer's range (ParamConstraint::clampUser; a fixed
// parameter ignores the user's value) and inside the parameter's own range; a parameter the user
// left out takes the designer's starting value (ParamConstraint::startValue). Whole-number
// parameters (flags, choices) are rounded. Built once per invocation when the scene is built, so
// looking a value up while the competence runs is an array read.
#include <string>
#include <string_view>
#include <vector>

#include "agents/competence/competence.h"
#include "world/scene_file.h"

namespace gp {

class UserParams {
 public:
  UserParams() = default;
  // Checks every name the user gave against the competence and tables the values. Throws
  // gp::Error("WHERE.params.PERIOD.PARAM: the competence FILE has no parameter ...") (likewise for
  // unknown periods and contacts, a per-contact parameter given under `params` and the reverse),
  // `where` being the invocation's JSON path (e.g. "actors[0].competences[1]") and `file` the
  // competence file as the scene names it.
  UserParams(const Competence& c, const CompetenceInvocationDesc& d, const std::string& where, const std::string& file);

  // The value of parameter `param` (index in competenceParams()) in period `period` (-1: before
  // the first period, the parameter's default), for contact index `contact` when it is per contact.
  double value(int period, size_t param, size_t contact = 0) const;
  // By name; throws gp::Error for an unknown parameter or contact name.
  double value(int period, std::string_view param, std::string_view contact = {}) const;

 private:
  size_t periods_ = 0, contacts_ = 0, slots_ = 1;
  std::vector<std::string> contactNames_;
  std::vector<double> values_;  // [(period * params + param) * slots + contact]
};

}  // namespace gp
