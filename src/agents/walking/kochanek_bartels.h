#pragma once
// The Kochanek-Bartels interpolating spline (thesis 6.2.1, Curve following; [KB84]): the actor's
// destinations are its control points; the curve passes through each. Between control points i and
// i+1 it is a cubic Hermite segment whose end tangents come from the neighbouring points, shaped by
// tension (tighter/looser), continuity (corner/overshoot) and bias (before/after the point).
// The parameter t runs from 0 at the first control point to n-1 at the last (integers at control
// points). The curve lies on the floor: points are (x, z) in metres.
#include <vector>

#include <glm/glm.hpp>

namespace gp {

struct KochanekBartelsParams {
  float tension = 0.0f;     // -1..1, default 0 (Catmull-Rom); 1 gives zero tangents (sharp)
  float continuity = 0.0f;  // -1..1, default 0; away from 0 the curve corners or overshoots
  float bias = 0.0f;        // -1..1, default 0; +1 leans the tangent towards the incoming side
};

class KochanekBartelsSpline {
 public:
  KochanekBartelsSpline() = default;
  explicit KochanekBartelsSpline(std::vector<glm::vec2> points, KochanekBartelsParams p = {});
  // Non-finite points are rejected (gp::Error); consecutive duplicates are dropped.
  void setPoints(std::vector<glm::vec2> points);
  void setParams(KochanekBartelsParams p);
  const std::vector<glm::vec2>& points() const { return pts_; }
  const KochanekBartelsParams& params() const { return params_; }
  bool empty() const { return pts_.empty(); }
  float maxParameter() const { return pts_.size() > 1 ? static_cast<float>(pts_.size() - 1) : 0.0f; }

  glm::vec2 point(float t) const;       // t clamped to [0, maxParameter]
  glm::vec2 derivative(float t) const;  // dP/dt (metres per unit parameter)
  float speed(float t) const { return glm::length(derivative(t)); }  // |dP/dt|
  // Arc length between two parameters (metres; Gauss-Legendre per segment; negative if t1 < t0).
  float arcLength(float t0, float t1) const;
  // The parameter whose point is nearest `p` among [t0, t1] (sampled then refined).
  float nearestParameter(glm::vec2 p, float t0 = 0.0f, float t1 = 1e30f) const;

 private:
  void tangents();
  float nearestSearch(glm::vec2 p, float t0, float t1) const;
  std::vector<glm::vec2> pts_, out_, in_;  // per point: outgoing and incoming tangents
  KochanekBartelsParams params_;
  // The last nearestParameter query and its answer: the walking agents ask for the same point
  // several times a frame. Cleared whenever the curve changes (tangents()).
  struct Nearest {
    bool valid = false;
    glm::vec2 p{0.0f};
    float t0 = 0, t1 = 0, t = 0;
  };
  mutable Nearest nearest_;
};

}  // namespace gp
