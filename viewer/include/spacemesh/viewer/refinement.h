// Progressive refinement: which frame the render worker should make next. While the camera
// moves the worker renders a coarse preview (a fraction of the full resolution) of the newest
// view; once the camera is still it renders that view at full resolution. A view change made
// while a frame is in flight is picked up when that frame comes back, so the worker never
// queues stale work.
#pragma once

#include <cstdint>
#include <optional>

namespace spacemesh::viewer {

struct RefinementRequest {
  uint64_t version = 0;  // the view version the frame shows
  bool full = false;     // full resolution, or the preview
};

class Refinement {
 public:
  // Something the picture depends on changed (camera, fov, shade, mesh...).
  void view_changed() { ++version_; }
  // The frame to start now, if any: nothing while one is in flight; the preview of a view not
  // yet rendered; the full frame of a still view shown only as a preview.
  std::optional<RefinementRequest> next(bool moving);
  // The frame of `request` came back (and is shown), or failed (shown = false).
  void delivered(const RefinementRequest& request, bool shown = true);
  // The newest view is on screen at full resolution and nothing is in flight.
  bool refined() const;
  bool in_flight() const { return in_flight_.has_value(); }
  uint64_t version() const { return version_; }

 private:
  uint64_t version_ = 1;
  uint64_t requested_version_ = 0;  // newest version a frame was started for
  bool requested_full_ = false;     // and whether that frame (or a later one of it) was full
  std::optional<RefinementRequest> in_flight_;
  std::optional<RefinementRequest> shown_;
};

}  // namespace spacemesh::viewer
