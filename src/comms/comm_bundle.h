#pragma once
// CommBundle: a named group of comms and of child bundles (an object's basic properties, an
// actor's attention parameters). Every comm has a dotted path from the root bundle, e.g.
// "actors.anna.attention.look_forward"; scene files, `--set PATH=VALUE` and the GUI's sliders all
// address comms by that path.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "comms/comm.h"

namespace gp {

class CommBundle {
 public:
  CommBundle(CommHost& host, std::string path) : host_(host), path_(std::move(path)) {}
  ~CommBundle();
  CommBundle(const CommBundle&) = delete;
  CommBundle& operator=(const CommBundle&) = delete;

  const std::string& path() const { return path_; }

  // The child bundle `name`, created if absent. Names may not contain '.'.
  CommBundle& child(std::string_view name);
  CommBundle* findChild(std::string_view name) const;
  // Removes a child bundle and every comm below it (a structural change: the caller re-runs).
  void removeChild(std::string_view name);

  template <class T>
  Comm<T>& addConst(std::string_view name, const T& value, CommInfo info = {}) {
    auto& c = add<T>(name, CommKind::Const, std::move(info));
    c.setConst(value);
    return c;
  }
  // A keyed comm, optionally with a first key at frame 0.
  template <class T>
  Comm<T>& addKeyed(std::string_view name, std::optional<T> first = std::nullopt, CommInfo info = {}) {
    auto& c = add<T>(name, CommKind::Keyed, std::move(info));
    if (first) c.setKey(0, *first);
    return c;
  }
  template <class T>
  Comm<T>& addContinuous(std::string_view name, std::optional<T> initial = std::nullopt, CommInfo info = {}) {
    auto& c = add<T>(name, CommKind::Continuous, std::move(info));
    if (initial) c.setInitial(*initial);
    return c;
  }

  // Looks up a comm by a path relative to this bundle. find() returns null when absent;
  // comm() throws gp::Error naming the path (and the nearest existing prefix).
  CommBase* find(std::string_view path) const;
  CommBase& comm(std::string_view path) const;
  template <class T>
  Comm<T>& get(std::string_view path) const {
    CommBase& c = comm(path);
    if (c.type() != typeid(T))
      throw Error("comm '" + c.path() + "' holds " + c.typeText() + ", not " + typeDescription<T>());
    return static_cast<Comm<T>&>(c);
  }

  // Sets a comm from text (`--set PATH=VALUE`): JSON syntax, or a bare word for string comms. A
  // path segment '*' stands for every child bundle at that place, in creation order
  // (`actors.*.walking.crowd_steering`): every comm it names must exist, and all are found before
  // any is set; a value one of them refuses (its type or range) throws with the ones before it set.
  void setFromText(std::string_view path, const std::string& text, int frame);
  // The comms a path names, '*' expanded as above (gp::Error naming the path when one is missing).
  void collect(std::string_view path, std::vector<CommBase*>& out) const;

  // Every comm below this bundle, depth first, in creation order (for listings and sliders).
  void forEach(const std::function<void(CommBase&)>& fn) const;
  const std::vector<std::string>& childOrder() const { return childOrder_; }
  const std::vector<std::string>& commOrder() const { return commOrder_; }

 private:
  template <class T>
  Comm<T>& add(std::string_view name, CommKind kind, CommInfo info) {
    checkName(name);
    const std::string key(name);
    if (comms_.count(key) || children_.count(key)) throw Error("'" + join(key) + "' is declared twice");
    auto c = std::make_unique<Comm<T>>(host_, join(key), kind, std::move(info));
    Comm<T>& ref = *c;
    comms_.emplace(key, std::move(c));
    commOrder_.push_back(key);
    host_.registerComm(ref);
    return ref;
  }
  std::string join(const std::string& name) const { return path_.empty() ? name : path_ + "." + name; }
  void checkName(std::string_view name) const;

  CommHost& host_;
  std::string path_;
  std::map<std::string, std::unique_ptr<CommBase>, std::less<>> comms_;
  std::map<std::string, std::unique_ptr<CommBundle>, std::less<>> children_;
  std::vector<std::string> commOrder_, childOrder_;
};

}  // namespace gp
