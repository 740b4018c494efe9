#pragma once
// What the kernel needs to know about a comm's value type: how to snapshot it, whether it is
// finite, whether two values are equal, how to read it from JSON text, and how to interpolate it.
// Trivially copyable types are snapshot by memcpy; std::string and std::vector<T> are handled
// here; any other type provides save(StateWriter&)/load(StateReader&) members.
#include <cmath>
#include <cstring>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <vector>

#include "comms/state_io.h"

namespace gp {

template <class T>
struct is_std_vector : std::false_type {};
template <class T, class A>
struct is_std_vector<std::vector<T, A>> : std::true_type {};

template <class T>
inline constexpr bool is_glm_vec = std::is_same_v<T, glm::vec2> || std::is_same_v<T, glm::vec3> ||
                                   std::is_same_v<T, glm::vec4> || std::is_same_v<T, glm::dvec2> ||
                                   std::is_same_v<T, glm::dvec3> || std::is_same_v<T, glm::dvec4>;
template <class T>
inline constexpr bool is_glm_quat = std::is_same_v<T, glm::quat> || std::is_same_v<T, glm::dquat>;

// Interpolable: linear and Hermite keys make sense (numbers, vectors, rotations). Everything else
// (bool, int, strings, enums, structs) is held from key to key.
template <class T>
inline constexpr bool is_interpolable = std::is_floating_point_v<T> || is_glm_vec<T> || is_glm_quat<T>;

// A type with its own save/load members is written by them even when it is trivially copyable:
// that is how a struct with padding keeps indeterminate padding bytes out of the state blobs
// (which must be bit-identical between runs).
template <class T>
concept HasOwnSave = requires(const T& t, T& u, StateWriter& w, StateReader& r) {
  t.save(w);
  u.load(r);
};

template <class T>
void saveValue(StateWriter& w, const T& v) {
  if constexpr (HasOwnSave<T>) {
    v.save(w);
  } else if constexpr (std::is_same_v<T, std::string>) {
    w.pod<uint32_t>(static_cast<uint32_t>(v.size()));
    w.raw(v.data(), v.size());
  } else if constexpr (is_std_vector<T>::value) {
    w.pod<uint32_t>(static_cast<uint32_t>(v.size()));
    if constexpr (std::is_trivially_copyable_v<typename T::value_type> && !HasOwnSave<typename T::value_type>) {
      w.raw(v.data(), v.size() * sizeof(typename T::value_type));
    } else {
      for (const auto& e : v) saveValue(w, e);
    }
  } else if constexpr (std::is_trivially_copyable_v<T>) {
    w.pod(v);
  } else {
    v.save(w);
  }
}

template <class T>
void loadValue(StateReader& r, T& v) {
  if constexpr (HasOwnSave<T>) {
    v.load(r);
  } else if constexpr (std::is_same_v<T, std::string>) {
    v.resize(r.pod<uint32_t>());
    r.raw(v.data(), v.size());
  } else if constexpr (is_std_vector<T>::value) {
    v.resize(r.pod<uint32_t>());
    if constexpr (std::is_trivially_copyable_v<typename T::value_type> && !HasOwnSave<typename T::value_type>) {
      r.raw(v.data(), v.size() * sizeof(typename T::value_type));
    } else {
      for (auto& e : v) loadValue(r, e);
    }
  } else if constexpr (std::is_trivially_copyable_v<T>) {
    r.pod(v);
  } else {
    v.load(r);
  }
}

// No NaN or infinity may reach a comm: every write is checked with this.
template <class T>
bool isFiniteValue(const T& v) {
  if constexpr (std::is_floating_point_v<T>) {
    return std::isfinite(v);
  } else if constexpr (is_glm_vec<T>) {
    for (int i = 0; i < T::length(); ++i)
      if (!std::isfinite(v[i])) return false;
    return true;
  } else if constexpr (is_glm_quat<T>) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(v.w);
  } else if constexpr (is_std_vector<T>::value) {
    for (const auto& e : v)
      if (!isFiniteValue(e)) return false;
    return true;
  } else if constexpr (requires(const T& t) { t.finite(); }) {
    return v.finite();
  } else {
    return true;
  }
}

template <class T>
bool equalValue(const T& a, const T& b) {
  if constexpr (std::equality_comparable<T>) {
    return a == b;
  } else {
    static_assert(std::is_trivially_copyable_v<T>, "comm value types need operator== or memcpy");
    return std::memcmp(&a, &b, sizeof(T)) == 0;
  }
}

// Human-readable type names for error messages ("expected a number").
template <class T>
const char* typeDescription() {
  if constexpr (std::is_same_v<T, bool>) return "true or false";
  else if constexpr (std::is_integral_v<T>) return "an integer";
  else if constexpr (std::is_floating_point_v<T>) return "a number";
  else if constexpr (std::is_same_v<T, std::string>) return "a string";
  else if constexpr (std::is_same_v<T, glm::vec2> || std::is_same_v<T, glm::dvec2>) return "an array of 2 numbers";
  else if constexpr (std::is_same_v<T, glm::vec3> || std::is_same_v<T, glm::dvec3>) return "an array of 3 numbers";
  else if constexpr (std::is_same_v<T, glm::vec4> || std::is_same_v<T, glm::dvec4>) return "an array of 4 numbers";
  else if constexpr (is_glm_quat<T>) return "a quaternion [x, y, z, w]";
  else return "a value of this comm's type";
}

// JSON conversion. Returns false (and leaves `out` alone) when `j` does not hold a T.
template <class T>
bool fromJsonValue(const nlohmann::json& j, T& out) {
  if constexpr (std::is_same_v<T, bool>) {
    if (!j.is_boolean()) return false;
    out = j.get<bool>();
    return true;
  } else if constexpr (std::is_integral_v<T>) {
    if (!j.is_number_integer() && !(j.is_number_float() && std::floor(j.get<double>()) == j.get<double>()))
      return false;
    out = static_cast<T>(j.get<double>());
    return true;
  } else if constexpr (std::is_floating_point_v<T>) {
    if (!j.is_number()) return false;
    out = static_cast<T>(j.get<double>());
    return true;
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (!j.is_string()) return false;
    out = j.get<std::string>();
    return true;
  } else if constexpr (is_glm_vec<T> || is_glm_quat<T>) {
    constexpr int n = is_glm_quat<T> ? 4 : T::length();
    if (!j.is_array() || static_cast<int>(j.size()) != n) return false;
    for (const auto& e : j)
      if (!e.is_number()) return false;
    T v{};
    if constexpr (is_glm_quat<T>) {
      v = T(j[3].get<double>(), j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
    } else {
      for (int i = 0; i < n; ++i) v[i] = static_cast<typename T::value_type>(j[i].get<double>());
    }
    out = v;
    return true;
  } else if constexpr (requires(T& t, const nlohmann::json& jj) { t.fromJson(jj); }) {
    return out.fromJson(j);
  } else {
    return false;
  }
}

template <class T>
nlohmann::json toJsonValue(const T& v) {
  if constexpr (std::is_arithmetic_v<T> || std::is_same_v<T, std::string>) {
    return v;
  } else if constexpr (is_glm_quat<T>) {
    return nlohmann::json::array({v.x, v.y, v.z, v.w});
  } else if constexpr (is_glm_vec<T>) {
    auto a = nlohmann::json::array();
    for (int i = 0; i < T::length(); ++i) a.push_back(v[i]);
    return a;
  } else if constexpr (requires(const T& t) { t.toJson(); }) {
    return v.toJson();
  } else {
    return nullptr;
  }
}

}  // namespace gp
