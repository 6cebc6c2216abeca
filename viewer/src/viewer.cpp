#include "spacemesh/viewer/viewer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "spacemesh/app/camera_path_file.h"
#include "spacemesh/io/atomic_file.h"
#include "spacemesh/io/surface_io.h"
#include "spacemesh/tracer/smooth.h"
#include "spacemesh/util/error.h"
#include "spacemesh/util/limits.h"

namespace spacemesh::viewer {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string number_text(double x) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", x);
  return text;
}

double parse_number(const std::string& text, const std::string& name) {
  size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(value))
    throw Error(name + " must be a finite number, got '" + text + "'", ErrorKind::kUsage);
  return value;
}

}  // namespace

// ---- Space -------------------------------------------------------------------------------------

Space::Space(PackedMesh mesh, std::optional<SpaceSpec> spec, std::string source,
             std::vector<SceneObject> objects)
    : mesh_(std::move(mesh)), spec_(std::move(spec)), source_(std::move(source)) {
  locator_ = std::make_unique<PointLocator>(mesh_);
  if (!objects.empty())
    objects_ = std::make_shared<const ObjectIndex>(index_objects(mesh_, std::move(objects)));
  Vec4 lo{}, hi{};
  for (size_t i = 0; i < mesh_.embedding.size(); ++i)
    for (int k = 0; k < 4; ++k) {
      const double x = mesh_.embedding[i][k];
      if (i == 0 || x < lo[k]) lo[k] = x;
      if (i == 0 || x > hi[k]) hi[k] = x;
    }
  // A metric space has no embedding: its size is the chart's (a scale for motion only).
  for (size_t i = 0; mesh_.embedding.empty() && i < mesh_.chart.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      const double x = mesh_.chart[i][k];
      if (i == 0 || x < lo[k]) lo[k] = x;
      if (i == 0 || x > hi[k]) hi[k] = x;
    }
  double d2 = 0;
  for (int k = 0; k < 4; ++k) d2 += (hi[k] - lo[k]) * (hi[k] - lo[k]);
  if (d2 > 0) size_ = std::sqrt(d2);
}

const NavigationMesh& Space::navigation(GeodesicModel geodesics) const {
  auto& slot = navigation_[geodesics];
  if (!slot) slot = std::make_unique<NavigationMesh>(mesh_, geodesics);
  return *slot;
}

std::shared_ptr<const Space> generate_space_for_viewer(const SpaceSpec& spec,
                                                       const std::string& source,
                                                       std::vector<SceneObject> objects) {
  GenerateOptions options;
  options.quiet = true;
  options.run_checks = true;
  GenerateResult result = generate_space(spec, options, read_surface);
  if (!result.checks.passed())
    throw Error("the re-meshed space fails spacemesh's checks:\n" + result.checks.summary());
  return std::make_shared<const Space>(pack_bases(result.mesh), spec, source, std::move(objects));
}

void scaled_size(const ViewSettings& settings, double scale, int& width, int& height) {
  width = std::max(1, static_cast<int>(std::lround(settings.width * scale)));
  height = std::max(1, static_cast<int>(std::lround(settings.height * scale)));
}

RgbImage render_view(const Space& space, const CameraSpec& spec, Walker& walker,
                     const ShadeSpec& shade, int32_t max_steps, double max_length, int samples) {
  const Camera camera(space.mesh(), space.locator(), spec);
  FrameOptions options;
  options.max_steps = max_steps;
  options.max_length = max_length;
  options.samples = samples;  // trace_frame refuses a bad count
  const std::vector<RayHit> hits = trace_frame(camera, walker, options);
  ShadeSpec with_objects = shade;
  with_objects.objects = space.objects().get();
  return shade_samples(space.mesh(), hits, spec.width, spec.height, samples, with_objects);
}

void attach_space_objects(const Space& space, Walker& walker) {
  walker.set_objects(space.objects());
}

// ---- RenderWorker ------------------------------------------------------------------------------

RenderWorker::RenderWorker() : thread_([this] { run(); }) {}

RenderWorker::~RenderWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void RenderWorker::submit(Job job) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = std::move(job);
    working_ = true;
  }
  wake_.notify_all();
}

std::optional<RenderWorker::Result> RenderWorker::poll() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::optional<Result> r = std::move(result_);
  result_.reset();
  return r;
}

std::optional<RenderWorker::Result> RenderWorker::wait() {
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return !working_; });
  std::optional<Result> r = std::move(result_);
  result_.reset();
  return r;
}

bool RenderWorker::busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return working_;
}

void RenderWorker::run() {
  // The walker of the last frame, kept while space, device and model stay the same (an OpenCL
  // walker compiles its kernel and uploads the mesh once).
  std::unique_ptr<Walker> walker;
  std::shared_ptr<const Space> walker_space;
  DeviceSpec walker_device;
  GeodesicModel walker_geodesics = GeodesicModel::kFlat;
  std::optional<Precision> walker_precision;
  for (;;) {
    Job job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return quit_ || job_.has_value(); });
      if (quit_) return;
      job = std::move(*job_);
      job_.reset();
    }
    Result result;
    result.request = job.request;
    result.samples = job.samples;
    const Clock::time_point start = Clock::now();
    try {
      const bool same = walker && walker_space == job.space &&
                        walker_device.kind == job.device.kind &&
                        walker_device.platform == job.device.platform &&
                        walker_device.device == job.device.device &&
                        walker_geodesics == job.geodesics && walker_precision == job.precision;
      if (!same) {
        walker.reset();
        std::string notice;
        walker = make_walker(
            job.space->mesh(), job.device, job.precision,
            [&notice](const std::string& text) { notice += (notice.empty() ? "" : "; ") + text; },
            job.geodesics);
        attach_space_objects(*job.space, *walker);
        walker_space = job.space;
        walker_device = job.device;
        walker_geodesics = job.geodesics;
        walker_precision = job.precision;
        result.notice = notice;
      }
      result.walker = walker->description();
      result.image = render_view(*job.space, job.camera, *walker, job.shade, job.max_steps,
                                 job.max_length, job.samples);
    } catch (const std::exception& e) {
      result.error = e.what();
      walker.reset();
      walker_space.reset();
    }
    result.seconds = seconds_since(start);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      result_ = std::move(result);
      working_ = false;
    }
    done_.notify_all();
  }
}

// ---- Viewer ------------------------------------------------------------------------------------

struct Viewer::Remesh {
  std::mutex mutex;
  bool done = false;
  std::shared_ptr<const Space> space;
  std::string error;
  SpaceSpec spec;
};

Viewer::Viewer(std::shared_ptr<const Space> space, ViewSettings settings, const ChartView& start,
               MotionParams motion)
    : space_(std::move(space)), settings_(std::move(settings)), motion_(motion) {
  state_ = navigation_state(space_->mesh(), space_->locator(), start, settings_.launch);
  (void)space_->navigation(settings_.geodesics);
  // Fails here, not in the worker, for a bad fov or size.
  (void)Camera(space_->mesh(), space_->locator(), camera_spec_at(settings_.scale));
}

Viewer::~Viewer() {
  if (remesh_thread_.joinable()) remesh_thread_.join();
}

ChartView Viewer::camera() const {
  return chart_view(space_->mesh(), state_, settings_.launch);
}

CameraSpec Viewer::camera_spec_at(double scale) const {
  CameraSpec base;
  base.fov_degrees = settings_.fov_degrees;
  scaled_size(settings_, scale, base.width, base.height);
  return camera_spec(camera(), settings_.launch, base);
}

std::optional<double> Viewer::areal_radius() const {
  // The radial spaces, whose embeddings put the sphere of areal radius r at |(X,Y,Z)| = r on
  // every sheet (meshing's space registry).
  static const char* const radial[] = {"blackhole", "wormhole", "blackhole-extruded",
                                       "wormhole-extruded"};
  bool is_radial = false;
  for (const char* name : radial) is_radial = is_radial || space_->mesh().space == name;
  if (!is_radial) return std::nullopt;
  const Vec4 p = embedding_point(space_->mesh(), state_.base, state_.position);
  return std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
}

void Viewer::changed() {
  refinement_.view_changed();
  if (recording()) record_keyframe();
}

void Viewer::turn(double yaw, double pitch, double roll) {
  if (yaw == 0 && pitch == 0 && roll == 0) return;
  state_ = spacemesh::turn(space_->mesh(), state_, {yaw, pitch, roll});
  changed();
}

void Viewer::step(const MotionInput& input, double yaw, double pitch, double dt) {
  clock_ += dt;
  bool moved = false;
  if (yaw != 0 || pitch != 0) {
    state_ = spacemesh::turn(space_->mesh(), state_, {yaw, pitch, 0});
    moved = true;
  }
  const std::array<double, 3> displacement = motion_.step(input, dt);
  static constexpr MoveDirection kAxes[3] = {MoveDirection::kForward, MoveDirection::kStrafe,
                                             MoveDirection::kVertical};
  for (int axis = 0; axis < 3; ++axis) {
    if (displacement[axis] == 0) continue;
    MoveOptions options;
    options.distance = displacement[axis];
    options.direction = kAxes[axis];
    const MoveResult r = move(space_->navigation(settings_.geodesics), state_, options);
    state_ = r.state;
    travelled_ += r.distance;
    move_status_ = move_status_name(r.status);
    if (r.distance > 0) moved = true;
    // At a boundary the camera stops on it; pressing on gains nothing.
    if (r.status != MoveStatus::kOk) motion_.stop_axis(axis);
  }
  if (moved) changed();
  pump();
}

void Viewer::pump() {
  if (std::optional<RenderWorker::Result> r = worker_.poll()) {
    const bool ok = r->error.empty();
    refinement_.delivered(r->request, ok);
    if (ok) {
      render_error_.clear();
      if (!r->walker.empty()) walker_description_ = r->walker;
      last_frame_seconds_ = r->seconds;
      shown_ = std::move(r);
      ++image_serial_;
    } else {
      render_error_ = r->error;
    }
  }
  collect_remesh();
  // A failed frame is not retried until the view changes (it would fail again): Refinement
  // has it as requested.
  if (const std::optional<RefinementRequest> request = refinement_.next(moving())) {
    RenderWorker::Job job;
    job.space = space_;
    job.camera =
        camera_spec_at(request->full ? settings_.scale : settings_.scale * settings_.preview_scale);
    job.shade = settings_.shade;
    job.geodesics = settings_.geodesics;
    job.device = settings_.device;
    job.precision = settings_.precision;
    job.max_steps = settings_.max_steps;
    job.max_length = settings_.max_length;
    // Supersampling is for the still view: the preview stays fast at one ray a pixel.
    job.samples = request->full ? settings_.samples : 1;
    job.request = *request;
    worker_.submit(std::move(job));
  }
}

bool Viewer::settled() const {
  return refinement_.refined() && !moving() && !remeshing();
}

bool Viewer::wait_settled(double timeout_seconds) {
  const Clock::time_point start = Clock::now();
  for (;;) {
    pump();
    if (settled()) return true;
    // A frame that failed leaves nothing to wait for.
    if (!render_error_.empty() && !refinement_.in_flight() && !remeshing()) return false;
    if (seconds_since(start) > timeout_seconds) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

// ---- settings ----------------------------------------------------------------------------------

void Viewer::set(const std::string& name, const std::string& value) {
  if (name == "fov") {
    set_fov(parse_number(value, "fov"));
  } else if (name == "shade") {
    set_shade(value);
  } else if (name == "scale") {
    set_scale(parse_number(value, "scale"));
  } else if (name == "samples") {
    size_t used = 0;
    int samples = 0;
    try {
      samples = std::stoi(value, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != value.size() || value.empty())
      throw Error("samples must be a whole number of rays per pixel, got '" + value + "'",
                  ErrorKind::kUsage);
    set_samples(samples);
  } else if (name == "geodesics") {
    set_geodesics(parse_geodesic_model(value, "geodesics"));
  } else if (name == "device") {
    set_device(parse_device_spec(value));
  } else if (name == "speed") {
    const double speed = parse_number(value, "speed");
    if (!(speed > 0)) throw Error("speed must be positive, got " + value, ErrorKind::kUsage);
    set_speed(speed);
  } else {
    throw Error("unknown setting '" + name + "'", ErrorKind::kUsage);
  }
}

void Viewer::set_fov(double degrees) {
  if (!(degrees > 0 && degrees < 180))
    throw Error("fov must be between 0 and 180 degrees, got " + number_text(degrees),
                ErrorKind::kUsage);
  settings_.fov_degrees = degrees;
  changed();
}

void Viewer::set_shade(const std::string& name) {
  static const std::pair<const char*, ShadeKind> kinds[] = {{"checker", ShadeKind::kChecker},
                                                            {"position", ShadeKind::kPosition},
                                                            {"boundary", ShadeKind::kBoundary},
                                                            {"depth", ShadeKind::kDepth},
                                                            {"steps", ShadeKind::kSteps}};
  for (const auto& [text, kind] : kinds)
    if (name == text) {
      settings_.shade = ShadeSpec{};
      settings_.shade.kind = kind;
      settings_.shade_name = name;
      changed();
      return;
    }
  throw Error("shade must be checker, position, boundary, depth or steps, got '" + name + "'",
              ErrorKind::kUsage);
}

void Viewer::set_scale(double scale) {
  if (!(scale > 0 && scale <= 1))
    throw Error("scale must be in (0, 1], got " + number_text(scale), ErrorKind::kUsage);
  settings_.scale = scale;
  changed();
}

void Viewer::set_samples(int samples) {
  (void)checked_samples(samples, "samples");
  // Refused before a frame would allocate it, as spacetrace render refuses it; at the full view's
  // size, which the resolution scale may reach later (spaceview checked it so at the start).
  int width = 0, height = 0;
  scaled_size(settings_, 1, width, height);
  require_memory(frame_memory_bytes(width, height, 0, samples), default_memory_limit(),
                 "a " + std::to_string(width) + "x" + std::to_string(height) + " frame of " +
                     std::to_string(samples) + " samples a pixel",
                 "use fewer samples or a smaller resolution");
  settings_.samples = samples;
  changed();
}

void Viewer::set_geodesics(GeodesicModel model) {
  if (model != GeodesicModel::kFlat && space_->mesh().vertex_normals.empty())
    throw Error(std::string("geodesics ") + geodesic_model_name(model) +
                    " needs vertex normals, which this mesh does not have",
                ErrorKind::kUsage);
  (void)space_->navigation(model);
  settings_.geodesics = model;
  changed();
}

void Viewer::set_device(const DeviceSpec& device) {
  settings_.device = device;
  changed();
}

// ---- live re-mesh ------------------------------------------------------------------------------

std::map<std::string, double> Viewer::parameters() const {
  const SpaceSpec* spec = pending_spec_    ? &*pending_spec_
                          : remesh_        ? &remesh_->spec
                          : space_->spec() ? &*space_->spec()
                                           : nullptr;
  if (!spec) return {};
  try {
    return parameter_values(spec->space, spec->parameters);
  } catch (const Error&) {
    return spec->parameters;
  }
}

void Viewer::set_parameter(const std::string& name, double value) {
  if (!space_->spec())
    throw Error(space_->source() +
                    " carries no spec to re-mesh from (open a spec file, or a .vtu that "
                    "spacemesh generate wrote)",
                ErrorKind::kUsage);
  SpaceSpec spec = pending_spec_ ? *pending_spec_ : remesh_ ? remesh_->spec : *space_->spec();
  std::map<std::string, double> given = spec.parameters;
  given[name] = value;
  // Unknown names fail now, naming the parameter; a value the generator rejects fails in the
  // re-mesh and keeps the old mesh.
  (void)parameter_values(spec.space, given);
  spec.parameters = given;
  start_remesh(std::move(spec));
}

bool Viewer::remeshing() const {
  return remesh_ != nullptr || pending_spec_.has_value();
}

void Viewer::start_remesh(SpaceSpec spec) {
  if (remesh_) {
    pending_spec_ = std::move(spec);  // the newest wins; the running one is not interrupted
    return;
  }
  if (remesh_thread_.joinable()) remesh_thread_.join();
  remesh_ = std::make_shared<Remesh>();
  remesh_->spec = spec;
  remesh_error_.clear();
  std::vector<SceneObject> objects;
  if (space_->objects()) objects = space_->objects()->objects;
  remesh_thread_ = std::thread(
      [remesh = remesh_, spec, source = space_->source(), objects = std::move(objects)]() mutable {
        std::shared_ptr<const Space> space;
        std::string error;
        try {
          space = generate_space_for_viewer(spec, source, std::move(objects));
        } catch (const std::exception& e) {
          error = e.what();
        }
        std::lock_guard<std::mutex> lock(remesh->mutex);
        remesh->space = std::move(space);
        remesh->error = std::move(error);
        remesh->done = true;
      });
}

void Viewer::collect_remesh() {
  if (!remesh_) return;
  {
    std::lock_guard<std::mutex> lock(remesh_->mutex);
    if (!remesh_->done) return;
  }
  remesh_thread_.join();
  std::shared_ptr<Remesh> done = std::move(remesh_);
  remesh_.reset();
  if (done->error.empty()) {
    try {
      swap_space(done->space);
    } catch (const std::exception& e) {
      remesh_error_ = e.what();
    }
  } else {
    remesh_error_ = "re-mesh failed, the old mesh is kept: " + done->error;
  }
  if (pending_spec_) {
    SpaceSpec next = std::move(*pending_spec_);
    pending_spec_.reset();
    start_remesh(std::move(next));
  }
}

void Viewer::swap_space(std::shared_ptr<const Space> space) {
  const ChartView view = camera();
  NavigationState state;
  try {
    state = navigation_state(space->mesh(), space->locator(), view, settings_.launch);
  } catch (const Error& e) {
    throw Error(
        std::string("the new mesh is not used, the camera's chart position is not in it (") +
        e.what() + ")");
  }
  GeodesicModel geodesics = settings_.geodesics;
  if (geodesics != GeodesicModel::kFlat && space->mesh().vertex_normals.empty())
    geodesics = GeodesicModel::kFlat;
  // A new mesh that smooth-quadratic cannot walk (other parameters than the space's defaults,
  // whose exact normals it would need) takes the library's default instead.
  if (geodesics == GeodesicModel::kSmoothQuadratic)
    geodesics = default_geodesic_model(space->mesh(), kConnectionRefusesNavigation).model;
  (void)space->navigation(geodesics);
  space_ = std::move(space);
  settings_.geodesics = geodesics;
  state_ = state;
  motion_.stop();
  changed();
}

// ---- recording ---------------------------------------------------------------------------------

void Viewer::start_recording(const std::string& path) {
  if (path.empty()) throw Error("record needs a file name", ErrorKind::kUsage);
  record_path_ = path;
  keyframes_.clear();
  record_keyframe();
}

void Viewer::record_keyframe() {
  // Keyframe times must increase: a second change within the same instant replaces the first.
  if (!keyframes_.empty() && keyframes_.back().time == clock_) keyframes_.pop_back();
  keyframes_.push_back({clock_, camera(), settings_.fov_degrees});
}

void Viewer::stop_recording() {
  if (!recording()) return;
  CameraPath path;
  for (const Keyframe& k : keyframes_) path.keyframes.push_back({k.time, k.view, k.fov});
  path.mesh = space_->source();
  const std::string file = record_path_;
  record_path_.clear();
  keyframes_.clear();
  // A path needs two keyframes: a recording in which the camera never moved holds the start
  // camera at both ends.
  if (path.keyframes.size() == 1) {
    CameraKeyframe end = path.keyframes.front();
    end.time += 1;
    path.keyframes.push_back(end);
  }
  app::write_camera_path(path, file);
}

}  // namespace spacemesh::viewer
