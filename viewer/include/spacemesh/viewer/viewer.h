// The viewer without its window: the space being viewed, the camera (a navigation state moved
// by the motion model along geodesics), progressive rendering on a worker thread, live re-meshing
// on another, the panel's settings and the camera-path recorder. spaceview's GLFW/ImGui main
// feeds it keys and draws what it renders; the scripted player and the tests drive it the same
// way. Nothing here touches GL.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "spacemesh/meshing/packed_bases.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/tracer/backends.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/navigation.h"
#include "spacemesh/tracer/render.h"
#include "spacemesh/tracer/scene.h"
#include "spacemesh/util/image.h"
#include "spacemesh/viewer/motion.h"
#include "spacemesh/viewer/refinement.h"

namespace spacemesh::viewer {

// One mesh and what is built from it once; shared (read-only) by the main thread and the render
// worker. Not movable: the locator and navigation data keep references to the mesh.
class Space {
 public:
  // `spec`: the spec the mesh was generated from (a spec file, or the .vtu's stored spec), which
  // makes its parameters editable; nullopt for a .bases or a mesh without one. `objects`: a
  // scene's objects (chart coordinates, docs/scenes.md), binned into this mesh's tets here, so
  // that every frame shows them; a re-mesh bins the same objects into the new mesh.
  Space(PackedMesh mesh, std::optional<SpaceSpec> spec, std::string source,
        std::vector<SceneObject> objects = {});
  Space(const Space&) = delete;
  Space& operator=(const Space&) = delete;
  const PackedMesh& mesh() const { return mesh_; }
  const PointLocator& locator() const { return *locator_; }
  const std::optional<SpaceSpec>& spec() const { return spec_; }
  const std::string& source() const { return source_; }
  // The scene's objects binned into this mesh (index_objects); null without objects.
  const std::shared_ptr<const ObjectIndex>& objects() const { return objects_; }
  // Built on first use per model (O(mesh)); main thread only.
  const NavigationMesh& navigation(GeodesicModel geodesics) const;
  // R^4 diagonal of the embedding's bounding box: the scale of default speeds.
  double size() const { return size_; }

 private:
  PackedMesh mesh_;
  std::unique_ptr<PointLocator> locator_;
  std::optional<SpaceSpec> spec_;
  std::string source_;
  std::shared_ptr<const ObjectIndex> objects_;
  double size_ = 1;
  mutable std::map<GeodesicModel, std::unique_ptr<NavigationMesh>> navigation_;
};

// Generates the space of `spec` and packs it (what a re-mesh does), with `objects` binned into
// it; throws Error naming what failed (a bad parameter, failed checks).
std::shared_ptr<const Space> generate_space_for_viewer(const SpaceSpec& spec,
                                                       const std::string& source,
                                                       std::vector<SceneObject> objects = {});

struct ViewSettings {
  ShadeSpec shade;
  std::string shade_name = "checker";
  double fov_degrees = 60;
  int width = 640, height = 360;  // the full view
  double scale = 1;               // resolution scale of the refined frame (0 < scale <= 1)
  double preview_scale = 0.25;    // of the refined frame, while moving
  // Rays per pixel of the refined frame, on spacetrace render's stratified grid (trace_frame's
  // FrameOptions::samples, shade_samples); the preview while moving stays at one ray a pixel.
  int samples = 1;
  GeodesicModel geodesics = GeodesicModel::kFlat;
  LaunchModel launch = LaunchModel::kAffine;
  DeviceSpec device;
  std::optional<Precision> precision;
  int32_t max_steps = 100000;
  double max_length = 0;  // every ray ends at this geodesic length (closed spaces); 0: none
};

// The frame size at a resolution scale (at least 1x1).
void scaled_size(const ViewSettings& settings, double scale, int& width, int& height);

// Renders frames on its own thread, one at a time, keeping the walker between frames of the same
// space, device and model.
class RenderWorker {
 public:
  struct Job {
    std::shared_ptr<const Space> space;
    CameraSpec camera;
    ShadeSpec shade;
    GeodesicModel geodesics = GeodesicModel::kFlat;
    DeviceSpec device;
    std::optional<Precision> precision;
    int32_t max_steps = 100000;
    double max_length = 0;
    int samples = 1;  // rays per pixel (the refined frame's; 1 for the preview)
    RefinementRequest request;
  };
  struct Result {
    RgbImage image;
    RefinementRequest request;
    int samples = 1;  // rays per pixel it was traced with
    double seconds = 0;
    std::string error;   // the frame failed (bad device, smooth model without normals...)
    std::string walker;  // the walker's description
    std::string notice;  // what make_walker said (a fallback)
  };
  RenderWorker();
  ~RenderWorker();
  void submit(Job job);          // one job at a time (Refinement keeps it so)
  std::optional<Result> poll();  // the finished frame, if any
  std::optional<Result> wait();  // blocks until the submitted frame is done
  bool busy() const;

 private:
  void run();
  mutable std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::optional<Job> job_;
  std::optional<Result> result_;
  bool working_ = false, quit_ = false;
  std::thread thread_;
};

// Renders a frame on the calling thread, as the worker does (the benchmark and the tests). The
// space's objects, if any, are drawn (headlit, as spacetrace render draws them): the walker must
// have them set (attach_space_objects). `samples` rays per pixel are traced and averaged by the
// tracer's own supersampling (trace_frame, shade_samples), exactly as spacetrace render does.
RgbImage render_view(const Space& space, const CameraSpec& camera, Walker& walker,
                     const ShadeSpec& shade, int32_t max_steps, double max_length = 0,
                     int samples = 1);

// Sets the space's objects (or none) on a walker made for its mesh.
void attach_space_objects(const Space& space, Walker& walker);

class Viewer {
 public:
  Viewer(std::shared_ptr<const Space> space, ViewSettings settings, const ChartView& start,
         MotionParams motion);
  ~Viewer();

  // One frame of input: the motion model steps by dt and the camera moves along geodesics
  // (forward, then strafe, then vertical), turns by yaw/pitch degrees first; then finished frames
  // and re-meshes are collected and the next frame is started.
  void step(const MotionInput& input, double yaw_degrees, double pitch_degrees, double dt);
  void turn(double yaw_degrees, double pitch_degrees, double roll_degrees);
  // Collects a finished frame / re-mesh and starts the next frame; step() calls it.
  void pump();
  // Blocks (pumping) until the view is settled or `timeout_seconds` pass; returns settled().
  bool wait_settled(double timeout_seconds);
  // Refined at full resolution, camera still, no re-mesh running.
  bool settled() const;
  bool moving() const { return motion_.moving(); }

  // The newest frame shown (preview or full); nullptr before the first.
  const RgbImage* image() const { return shown_ ? &shown_->image : nullptr; }
  bool image_full() const { return shown_ && shown_->request.full; }
  int image_samples() const { return shown_ ? shown_->samples : 0; }  // rays per pixel
  uint64_t image_serial() const { return image_serial_; }  // changes with every new frame
  const std::string& render_error() const { return render_error_; }
  const std::string& walker_description() const { return walker_description_; }
  double last_frame_seconds() const { return last_frame_seconds_; }

  // Settings (the panel and `set` in scripts). Each throws Error naming the bad value and keeps
  // the old one.
  const ViewSettings& settings() const { return settings_; }
  void set(const std::string& name, const std::string& value);
  void set_fov(double degrees);
  void set_shade(const std::string& name);  // checker | position | boundary | depth | steps
  void set_scale(double scale);
  void set_samples(int samples);  // of the refined frame; the preview keeps one ray a pixel
  void set_geodesics(GeodesicModel model);
  void set_device(const DeviceSpec& device);
  void set_speed(double speed) { motion_.set_max_speed(speed); }
  double speed() const { return motion_.params().max_speed; }

  // Live re-mesh: the space's parameters (empty without a spec), and setting one starts a
  // re-mesh in the background; when it is ready the new mesh replaces the old one with the camera
  // at the same chart position. A failing re-mesh keeps the old mesh; remesh_error() says why.
  std::map<std::string, double> parameters() const;
  void set_parameter(const std::string& name, double value);
  bool remeshing() const;
  const std::string& remesh_error() const { return remesh_error_; }
  const Space& space() const { return *space_; }

  // The camera.
  const NavigationState& state() const { return state_; }
  ChartView camera() const;
  CameraSpec camera_spec_at(double scale) const;
  // |(X,Y,Z)| of the eye's embedding point, for radial spaces (the areal radius r); else nullopt.
  std::optional<double> areal_radius() const;
  double travelled() const { return travelled_; }                  // R^4 length moved in total
  const std::string& move_status() const { return move_status_; }  // "ok", "boundary", ...
  double clock() const { return clock_; }                          // seconds of stepped time

  // Camera-path recording: every step that changes the camera adds a keyframe (time, eye, look,
  // up, fov); stop writes them atomically as TOML (docs/spaceview.md "Camera paths").
  void start_recording(const std::string& path);
  void stop_recording();  // throws Error if the file cannot be written
  bool recording() const { return !record_path_.empty(); }
  size_t recorded_keyframes() const { return keyframes_.size(); }

 private:
  struct Keyframe {
    double time;
    ChartView view;
    double fov;
  };
  void changed();
  void record_keyframe();
  void start_remesh(SpaceSpec spec);
  void collect_remesh();
  void swap_space(std::shared_ptr<const Space> space);

  std::shared_ptr<const Space> space_;
  ViewSettings settings_;
  NavigationState state_;
  MotionModel motion_;
  Refinement refinement_;
  RenderWorker worker_;
  std::optional<RenderWorker::Result> shown_;
  uint64_t image_serial_ = 0;
  std::string render_error_, walker_description_;
  double last_frame_seconds_ = 0;
  double travelled_ = 0, clock_ = 0;
  std::string move_status_ = "ok";

  // The re-mesh thread and what it hands back.
  struct Remesh;
  std::shared_ptr<Remesh> remesh_;
  std::thread remesh_thread_;
  std::string remesh_error_;
  std::optional<SpaceSpec> pending_spec_;  // the newest asked for while one runs

  std::string record_path_;
  std::vector<Keyframe> keyframes_;
};

}  // namespace spacemesh::viewer
