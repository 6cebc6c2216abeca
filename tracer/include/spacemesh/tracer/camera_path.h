// Camera paths for animations: keyframed cameras interpolated in the chart, or a geodesic flight
// (a start camera flown along its look at a constant speed, optionally turning at constant
// rates). The file format lives in io (camera_path_file.h); `spacetrace animate --path` and the
// viewer's recorder use these types.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "spacemesh/tracer/navigation.h"

namespace spacemesh {

struct CameraKeyframe {
  double time = 0;  // seconds, strictly increasing along a path
  ChartView view;   // look and up need not be unit or orthogonal: the Camera orthonormalises
  double fov_degrees = 60;
};

// A flight along geodesics: frame k of an animation at `fps` frames/s is the start camera turned
// by k/fps seconds of the rates and moved k*speed/fps forward. With zero rates that is one move of
// length k*speed/fps from the start, exactly `spacetrace fly --forward`; with turning, the camera
// turns and moves in steps of one frame (the path a viewer at that frame rate would fly).
struct GeodesicFlight {
  ChartView start;
  double speed = 1;     // R^4 length per second
  double duration = 2;  // seconds
  double fov_degrees = 60;
  TurnOptions rates;  // degrees per second (yaw, pitch, roll)
  bool turns() const {
    return rates.yaw_degrees != 0 || rates.pitch_degrees != 0 || rates.roll_degrees != 0;
  }
};

// Exactly one of the two is set.
struct CameraPath {
  std::vector<CameraKeyframe> keyframes;  // at least two, times increasing
  std::optional<GeodesicFlight> flight;
  // The mesh the path was recorded in (the viewer writes it), for the reader's information: the
  // animation runs in whatever mesh it is given.
  std::string mesh;
  double duration() const;  // seconds from the first keyframe (or the flight's start) to the end
};

// The keyframed camera at time t (clamped to the keyframes' span); at a keyframe's time, that
// keyframe exactly. The eye follows a centripetal
// Catmull-Rom spline through the keyframe eyes (C1, passes through every keyframe, no overshoot
// loops); look and up are interpolated by the angle between consecutive keyframes' directions
// (a chart slerp) and fov linearly. This is interpolation in the chart, not a geodesic: a path
// between keyframes is only as meaningful as the chart is (docs/tracer.md). Throws Error for
// fewer than two keyframes, times not increasing, or consecutive looks (or ups) that are opposite.
CameraKeyframe keyframe_camera_at(const std::vector<CameraKeyframe>& keyframes, double t);

// Checks a path's own consistency (counts, times, finite values, positive speed and duration, fov
// in (0, 180)); names the keyframe or field. Throws Error.
void validate_camera_path(const CameraPath& path);

}  // namespace spacemesh
