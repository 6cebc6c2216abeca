// Keyframe interpolation of camera paths (camera_path.h).
#include "spacemesh/tracer/camera_path.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "spacemesh/util/error.h"

namespace spacemesh {

namespace {

double length(const Vec3& v) {
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}
Vec3 scaled(const Vec3& v, double s) {
  return {v[0] * s, v[1] * s, v[2] * s};
}
Vec3 plus(const Vec3& a, const Vec3& b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
Vec3 minus(const Vec3& a, const Vec3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
bool finite(const Vec3& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

std::string keyframe_name(size_t i) {
  return "keyframe " + std::to_string(i + 1);
}

// The direction a fraction s of the way from a to b by angle (slerp of the unit directions),
// scaled to unit chart length. Opposite directions have no unique arc and are refused.
Vec3 slerp_direction(const Vec3& a, const Vec3& b, double s, const std::string& what) {
  const Vec3 ua = scaled(a, 1 / length(a)), ub = scaled(b, 1 / length(b));
  const double c = std::clamp(ua[0] * ub[0] + ua[1] * ub[1] + ua[2] * ub[2], -1.0, 1.0);
  const double angle = std::acos(c);
  if (angle > M_PI - 1e-6)
    throw Error(what +
                " are opposite: the turn between them has no unique direction; add a "
                "keyframe between them");
  if (angle < 1e-9) return plus(scaled(ua, 1 - s), scaled(ub, s));
  const double k = 1 / std::sin(angle);
  return plus(scaled(ua, std::sin((1 - s) * angle) * k), scaled(ub, std::sin(s * angle) * k));
}

// Centripetal Catmull-Rom (alpha = 1/2) on the segment p1..p2 at fraction s, in the Barry-Goldman
// pyramidal form. Coincident control points fall back to uniform knot spacing there.
Vec3 catmull_rom(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3, double s) {
  auto knot = [](const Vec3& a, const Vec3& b) {
    const double d = std::sqrt(length(minus(b, a)));
    return d > 1e-12 ? d : 1.0;
  };
  const double t0 = 0, t1 = t0 + knot(p0, p1), t2 = t1 + knot(p1, p2), t3 = t2 + knot(p2, p3);
  const double t = t1 + s * (t2 - t1);
  auto lerp = [t](const Vec3& a, const Vec3& b, double ta, double tb) {
    return plus(scaled(a, (tb - t) / (tb - ta)), scaled(b, (t - ta) / (tb - ta)));
  };
  const Vec3 a1 = lerp(p0, p1, t0, t1), a2 = lerp(p1, p2, t1, t2), a3 = lerp(p2, p3, t2, t3);
  const Vec3 b1 = lerp(a1, a2, t0, t2), b2 = lerp(a2, a3, t1, t3);
  return lerp(b1, b2, t1, t2);
}

void validate_keyframes(const std::vector<CameraKeyframe>& keyframes) {
  if (keyframes.size() < 2)
    throw Error("a keyframed camera path needs at least two keyframes, got " +
                std::to_string(keyframes.size()));
  for (size_t i = 0; i < keyframes.size(); ++i) {
    const CameraKeyframe& k = keyframes[i];
    const std::string name = keyframe_name(i);
    if (!std::isfinite(k.time)) throw Error(name + ": time must be a finite number");
    if (i > 0 && !(k.time > keyframes[i - 1].time))
      throw Error(name + ": time " + std::to_string(k.time) +
                  " must be later than the keyframe before (" +
                  std::to_string(keyframes[i - 1].time) + ")");
    if (!finite(k.view.eye)) throw Error(name + ": eye must be finite");
    if (!finite(k.view.look) || length(k.view.look) == 0)
      throw Error(name + ": look must be a finite, non-zero vector");
    if (!finite(k.view.up) || length(k.view.up) == 0)
      throw Error(name + ": up must be a finite, non-zero vector");
    if (!(k.fov_degrees > 0 && k.fov_degrees < 180))
      throw Error(name + ": fov must be in (0, 180) degrees, got " + std::to_string(k.fov_degrees));
  }
}

}  // namespace

double CameraPath::duration() const {
  if (flight) return flight->duration;
  if (keyframes.size() < 2) return 0;
  return keyframes.back().time - keyframes.front().time;
}

void validate_camera_path(const CameraPath& path) {
  if (path.flight && !path.keyframes.empty())
    throw Error("a camera path is either keyframes or a flight, not both");
  if (!path.flight) {
    validate_keyframes(path.keyframes);
    return;
  }
  const GeodesicFlight& f = *path.flight;
  if (!finite(f.start.eye)) throw Error("flight: eye must be finite");
  if (!finite(f.start.look) || length(f.start.look) == 0)
    throw Error("flight: look must be a finite, non-zero vector");
  if (!finite(f.start.up) || length(f.start.up) == 0)
    throw Error("flight: up must be a finite, non-zero vector");
  if (!std::isfinite(f.speed)) throw Error("flight: speed must be a finite number");
  if (!(f.duration > 0 && std::isfinite(f.duration)))
    throw Error("flight: duration must be a positive number of seconds");
  if (!(f.fov_degrees > 0 && f.fov_degrees < 180))
    throw Error("flight: fov must be in (0, 180) degrees, got " + std::to_string(f.fov_degrees));
  for (double rate : {f.rates.yaw_degrees, f.rates.pitch_degrees, f.rates.roll_degrees})
    if (!std::isfinite(rate)) throw Error("flight: turn rates must be finite");
}

CameraKeyframe keyframe_camera_at(const std::vector<CameraKeyframe>& keyframes, double t) {
  validate_keyframes(keyframes);
  t = std::clamp(t, keyframes.front().time, keyframes.back().time);
  // At a keyframe's own time its camera as given, so that frame renders exactly as `render` of
  // that camera would (slerp would only round-trip it to the last bit).
  for (const CameraKeyframe& k : keyframes)
    if (k.time == t) return k;
  // The segment [i, i+1] holding t; the last keyframe's time belongs to the last segment.
  size_t i = 0;
  while (i + 2 < keyframes.size() && t >= keyframes[i + 1].time) ++i;
  const CameraKeyframe& a = keyframes[i];
  const CameraKeyframe& b = keyframes[i + 1];
  const double s = (t - a.time) / (b.time - a.time);
  // The end segments mirror their outer neighbour, so the spline passes straight through there.
  const Vec3 before = i > 0 ? keyframes[i - 1].view.eye : minus(scaled(a.view.eye, 2), b.view.eye);
  const Vec3 after = i + 2 < keyframes.size() ? keyframes[i + 2].view.eye
                                              : minus(scaled(b.view.eye, 2), a.view.eye);
  CameraKeyframe k;
  k.time = t;
  k.view.eye = catmull_rom(before, a.view.eye, b.view.eye, after, s);
  const std::string between = keyframe_name(i) + " and " + keyframe_name(i + 1);
  k.view.look = slerp_direction(a.view.look, b.view.look, s, "the looks of " + between);
  k.view.up = slerp_direction(a.view.up, b.view.up, s, "the ups of " + between);
  k.fov_degrees = a.fov_degrees + s * (b.fov_degrees - a.fov_degrees);
  return k;
}

}  // namespace spacemesh
