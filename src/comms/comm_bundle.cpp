#include "comms/comm_bundle.h"

#include <algorithm>
#include <functional>

#include "agents/agent.h"

namespace gp {

void CommBase::unsubscribe(Agent& a) {
  dependents_.erase(std::remove(dependents_.begin(), dependents_.end(), &a), dependents_.end());
}

void CommBase::setFromText(const std::string& text, int frame) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    if (type() == typeid(std::string)) {
      j = text;  // a bare word for a string comm
    } else {
      throw Error("comm '" + path() + "': expected " + typeText() + ", got '" + text + "'");
    }
  }
  setFromJson(j, frame);
}

CommBundle::~CommBundle() {
  for (auto& [name, c] : comms_) host_.unregisterComm(*c);
}

void CommBundle::checkName(std::string_view name) const {
  if (name.empty()) throw Error("an empty name in bundle '" + path_ + "'");
  if (name.find('.') != std::string_view::npos)
    throw Error("name '" + std::string(name) + "' in bundle '" + path_ + "' contains '.'");
}

CommBundle& CommBundle::child(std::string_view name) {
  if (auto it = children_.find(name); it != children_.end()) return *it->second;
  checkName(name);
  const std::string key(name);
  if (comms_.count(key)) throw Error("'" + join(key) + "' is already a comm, not a bundle");
  auto b = std::make_unique<CommBundle>(host_, join(key));
  CommBundle& ref = *b;
  children_.emplace(key, std::move(b));
  childOrder_.push_back(key);
  return ref;
}

CommBundle* CommBundle::findChild(std::string_view name) const {
  auto it = children_.find(name);
  return it == children_.end() ? nullptr : it->second.get();
}

void CommBundle::removeChild(std::string_view name) {
  auto it = children_.find(name);
  if (it == children_.end()) return;
  children_.erase(it);
  childOrder_.erase(std::find(childOrder_.begin(), childOrder_.end(), name));
}

CommBase* CommBundle::find(std::string_view path) const {
  const CommBundle* b = this;
  while (true) {
    const size_t dot = path.find('.');
    if (dot == std::string_view::npos) {
      auto it = b->comms_.find(path);
      return it == b->comms_.end() ? nullptr : it->second.get();
    }
    b = b->findChild(path.substr(0, dot));
    if (!b) return nullptr;
    path = path.substr(dot + 1);
  }
}

CommBase& CommBundle::comm(std::string_view path) const {
  if (CommBase* c = find(path)) return *c;
  // Name the longest prefix that exists, so a typo is easy to find.
  const CommBundle* b = this;
  std::string_view rest = path;
  std::string known = path_;
  while (true) {
    const size_t dot = rest.find('.');
    if (dot == std::string_view::npos) break;
    const CommBundle* next = b->findChild(rest.substr(0, dot));
    if (!next) break;
    b = next;
    known = b->path_;
    rest = rest.substr(dot + 1);
  }
  std::string msg = "no comm '" + join(std::string(path)) + "'";
  if (!known.empty()) msg += " (bundle '" + known + "' exists";
  std::string names;
  for (const auto& n : b->commOrder_) names += (names.empty() ? "" : ", ") + n;
  for (const auto& n : b->childOrder_) names += (names.empty() ? "" : ", ") + n;
  if (!known.empty()) msg += names.empty() ? ")" : "; it has: " + names + ")";
  else if (!names.empty()) msg += " (the root has: " + names + ")";
  throw Error(msg);
}

void CommBundle::collect(std::string_view path, std::vector<CommBase*>& out) const {
  // The first segment that is exactly '*'.
  constexpr size_t npos = std::string_view::npos;
  size_t star = npos;
  for (size_t at = 0;;) {
    const size_t dot = path.find('.', at);
    if (path.substr(at, dot == npos ? npos : dot - at) == "*") {
      star = at;
      break;
    }
    if (dot == npos) break;
    at = dot + 1;
  }
  if (star == npos) {
    out.push_back(&comm(path));
    return;
  }
  if (star + 1 >= path.size()) throw Error("'" + std::string(path) + "': '*' stands for a bundle, so a comm name must follow it");
  const std::string_view prefix = star == 0 ? std::string_view{} : path.substr(0, star - 1);
  const std::string_view rest = path.substr(star + 2);
  const CommBundle* b = this;
  for (std::string_view left = prefix; !left.empty();) {
    const size_t dot = left.find('.');
    const std::string_view name = left.substr(0, dot);
    b = b->findChild(name);
    if (!b) throw Error("'" + std::string(path) + "': no bundle '" + join(std::string(prefix)) + "'");
    left = dot == std::string_view::npos ? std::string_view{} : left.substr(dot + 1);
  }
  if (b->childOrder_.empty()) throw Error("'" + std::string(path) + "': bundle '" + b->path_ + "' has no bundles for '*' to stand for");
  for (const auto& n : b->childOrder_) b->children_.find(n)->second->collect(rest, out);
}

void CommBundle::setFromText(std::string_view path, const std::string& text, int frame) {
  // Every comm the path names is found before any is set, so a misspelt name changes nothing.
  std::vector<CommBase*> targets;
  collect(path, targets);
  for (CommBase* c : targets) c->setFromText(text, frame);
}

void CommBundle::forEach(const std::function<void(CommBase&)>& fn) const {
  for (const auto& n : commOrder_) fn(*comms_.find(n)->second);
  for (const auto& n : childOrder_) children_.find(n)->second->forEach(fn);
}

}  // namespace gp
