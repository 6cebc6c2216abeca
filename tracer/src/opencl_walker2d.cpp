// The OpenCL host of the 2D walk: builds walk2d.cl (embedded at build time, or from
// SPACEMESH_KERNEL_DIR for kernel development) in float, uploads the triangle frames once, and
// walks batches of launched rays in place (start state in, end state out).
#ifndef CL_TARGET_OPENCL_VERSION
#define CL_TARGET_OPENCL_VERSION 120
#endif
#include <CL/cl.h>

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "opencl_program.h"
#include "spacemesh/tracer/walker2d.h"
#include "spacemesh/util/error.h"
#include "walker2d_impl.h"

namespace spacemesh {

const std::string& embedded_walk2d_kernel_source();  // generated from walk2d.cl

namespace {

using FloatTriangle = kernel2d_float::Sm2Triangle;
using FloatRay = kernel2d_float::Sm2Ray;
using FloatSmooth = kernel2d_float::Sm2Smooth;

using opencl::check;
using opencl::make_read_buffer;

std::string device_name(cl_device_id id) {
  return opencl::device_string(id, CL_DEVICE_NAME);
}

// The frames in float: what the device walks. Indices and boundary ids are copied as they are.
std::vector<FloatTriangle> float_triangles(const SurfaceWalker::Impl& impl) {
  std::vector<FloatTriangle> out(impl.triangles.size());
  for (size_t t = 0; t < out.size(); ++t) {
    const kernel2d_double::Sm2Triangle& d = impl.triangles[t];
    FloatTriangle& f = out[t];
    f.x1 = static_cast<float>(d.x1);
    f.x2 = static_cast<float>(d.x2);
    f.y2 = static_cast<float>(d.y2);
    for (int e = 0; e < 3; ++e) {
      f.neighbour[e] = d.neighbour[e];
      f.neighbour_edge[e] = d.neighbour_edge[e];
      f.boundary[e] = d.boundary[e];
    }
  }
  return out;
}

// The smooth records in float.
std::vector<FloatSmooth> float_smooth(const SurfaceWalker::Impl& impl) {
  std::vector<FloatSmooth> out(impl.smooth.size());
  for (size_t t = 0; t < out.size(); ++t) {
    const kernel2d_double::Sm2Smooth& d = impl.smooth[t];
    FloatSmooth& f = out[t];
    for (int c = 0; c < 9; ++c) f.normal[c] = static_cast<float>(d.normal[c]);
    for (int e = 0; e < 3; ++e) {
      f.hinge_cos[e] = static_cast<float>(d.hinge_cos[e]);
      f.hinge_sin[e] = static_cast<float>(d.hinge_sin[e]);
    }
    f.smooth = d.smooth;
  }
  return out;
}

using FloatPathPoint = kernel2d_float::Sm2PathPoint;

// The device memory one trace() batch may take for its path buffers; more rays than fit are
// walked with less room each, and the rays that overflow it are walked again in chunks that fit.
constexpr size_t kPathBufferBudget = size_t{256} << 20;
// The first pass's room per ray by default: enough for the paths of a fan across a mesh of a
// few tens of thousands of triangles (a few hundred crossings), not max_steps + 1 (100001 by
// default), which would make the buffer of a large fan far larger than its paths.
constexpr size_t kPathFirstCapacity = 2048;

// The kernel's start state of a launched ray, in float.
FloatRay float_start(const SurfaceRay& ray, double max_length) {
  const kernel2d_double::Sm2Ray d = surface_kernel_ray(ray, max_length);
  FloatRay f{};
  f.triangle = d.triangle;
  for (int k = 0; k < 3; ++k) f.b[k] = static_cast<float>(d.b[k]);
  f.dx = static_cast<float>(d.dx);
  f.dy = static_cast<float>(d.dy);
  f.length = 0;
  f.crossings = 0;
  f.status = d.status;
  f.boundary = d.boundary;
  f.max_length = static_cast<float>(d.max_length);
  return f;
}

// A walked float state as the double record surface_hit reads.
kernel2d_double::Sm2Ray double_state(const FloatRay& f) {
  kernel2d_double::Sm2Ray d{};
  d.triangle = f.triangle;
  for (int k = 0; k < 3; ++k) d.b[k] = f.b[k];
  d.dx = f.dx;
  d.dy = f.dy;
  d.length = f.length;
  d.crossings = f.crossings;
  d.status = f.status;
  d.boundary = f.boundary;
  d.max_length = f.max_length;
  return d;
}

class OpenClSurfaceRayWalker : public SurfaceRayWalker {
 public:
  OpenClSurfaceRayWalker(const SurfaceWalker& walker, cl_platform_id platform, cl_device_id device)
      : walker_(walker), device_name_(device_name(device)) {
    cl_int status = CL_SUCCESS;
    const cl_context_properties properties[] = {
        CL_CONTEXT_PLATFORM, reinterpret_cast<cl_context_properties>(platform), 0};
    context_ = clCreateContext(properties, 1, &device, nullptr, nullptr, &status);
    check(status, "clCreateContext");
    queue_ = clCreateCommandQueue(context_, device, 0, &status);
    check(status, "clCreateCommandQueue");
    build_program(device);
    check_layout();
    kernel_ = clCreateKernel(program_, "sm2_walk_rays", &status);
    check(status, "clCreateKernel(sm2_walk_rays)");
    trace_kernel_ = clCreateKernel(program_, "sm2_trace_rays", &status);
    check(status, "clCreateKernel(sm2_trace_rays)");
    cl_ulong max_alloc = 0;
    check(clGetDeviceInfo(device, CL_DEVICE_MAX_MEM_ALLOC_SIZE, sizeof max_alloc, &max_alloc,
                          nullptr),
          "clGetDeviceInfo(CL_DEVICE_MAX_MEM_ALLOC_SIZE)");
    max_alloc_ = static_cast<size_t>(max_alloc);
    const std::vector<FloatTriangle> triangles = float_triangles(walker.impl());
    triangle_count_ = static_cast<cl_int>(triangles.size());
    triangles_ = make_read_buffer(context_, triangles, "triangles");
    const std::vector<FloatSmooth> smooth = float_smooth(walker.impl());
    smooth_ = make_read_buffer(context_, smooth, "smooth");
  }

  ~OpenClSurfaceRayWalker() override {
    if (triangles_) clReleaseMemObject(triangles_);
    if (smooth_) clReleaseMemObject(smooth_);
    if (kernel_) clReleaseKernel(kernel_);
    if (trace_kernel_) clReleaseKernel(trace_kernel_);
    if (program_) clReleaseProgram(program_);
    if (queue_) clReleaseCommandQueue(queue_);
    if (context_) clReleaseContext(context_);
  }

  std::vector<Ray2DHit> walk(const std::vector<SurfaceRay>& rays, int max_steps) override {
    std::vector<Ray2DHit> hits(rays.size());
    // A zero direction ends at its start (SurfaceWalker::walk says so); the rest go to the device.
    std::vector<size_t> walked;
    std::vector<FloatRay> states;
    const double max_length = walker_.max_length();
    for (size_t n = 0; n < rays.size(); ++n) {
      if (!(rays[n].dx != 0 || rays[n].dy != 0)) {
        hits[n] = walker_.walk(rays[n], max_steps);
        continue;
      }
      const FloatRay f = float_start(rays[n], max_length);
      walked.push_back(n);
      states.push_back(f);
    }
    if (states.empty()) return hits;
    cl_int status = CL_SUCCESS;
    cl_mem buffer = clCreateBuffer(context_, CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR,
                                   states.size() * sizeof(FloatRay), states.data(), &status);
    check(status, "clCreateBuffer(rays)");
    const cl_int count = static_cast<cl_int>(states.size());
    const cl_int steps = max_steps;
    const cl_int model = kernel_geodesics_2d(walker_.geodesics());
    status = walk_args(kernel_, buffer, count, steps, model).status();
    const size_t global = states.size();
    if (status == CL_SUCCESS)
      status = clEnqueueNDRangeKernel(queue_, kernel_, 1, nullptr, &global, nullptr, 0, nullptr,
                                      nullptr);
    if (status == CL_SUCCESS)
      status = clEnqueueReadBuffer(queue_, buffer, CL_TRUE, 0, states.size() * sizeof(FloatRay),
                                   states.data(), 0, nullptr, nullptr);
    clReleaseMemObject(buffer);
    check(status, "running sm2_walk_rays");
    for (size_t i = 0; i < walked.size(); ++i) {
      const kernel2d_double::Sm2Ray d = double_state(states[i]);
      hits[walked[i]] = surface_hit(walker_, d);
    }
    return hits;
  }

  std::vector<SurfacePath> trace(const std::vector<SurfaceRay>& rays, int max_steps) override {
    std::vector<SurfacePath> paths(rays.size());
    buffers_ = SurfacePathBuffers{};
    // A zero direction ends at its start, unrecorded, as on the CPU; the rest go to the device.
    std::vector<size_t> walked;
    std::vector<FloatRay> starts;
    for (size_t n = 0; n < rays.size(); ++n) {
      if (!(rays[n].dx != 0 || rays[n].dy != 0)) {
        paths[n].hit = walker_.walk(rays[n], max_steps);
        continue;
      }
      walked.push_back(n);
      starts.push_back(float_start(rays[n], walker_.max_length()));
    }
    if (starts.empty()) return paths;
    // A path has at most max_steps + 1 points (the start and one per step).
    const int most = max_steps < std::numeric_limits<int>::max() ? max_steps + 1 : max_steps;
    const size_t budget = std::min(kPathBufferBudget, max_alloc_);
    const size_t fits =
        std::min(kPathFirstCapacity, budget / (starts.size() * sizeof(FloatPathPoint)));
    const int capacity =
        path_capacity_ > 0
            ? std::min(path_capacity_, most)
            : static_cast<int>(std::clamp<size_t>(fits, 1, static_cast<size_t>(most)));
    buffers_.capacity = capacity;
    std::vector<size_t> overflowed;  // indices into starts
    std::vector<int> counts;
    std::vector<FloatPathPoint> points;
    std::vector<size_t> first_point;
    std::vector<FloatRay> ends = starts;
    run_trace(ends, max_steps, capacity, counts, points, first_point);
    for (size_t i = 0; i < ends.size(); ++i) {
      if (counts[i] > capacity) {
        overflowed.push_back(i);
        continue;
      }
      store(paths[walked[i]], ends[i], &points[first_point[i]], counts[i]);
    }
    buffers_.overflowed = overflowed.size();
    if (overflowed.empty()) return paths;
    // Every overflowed ray is walked again, with room for the longest (the count is exact: the
    // first pass walked each to its end), in chunks that keep to the budget.
    int rerun = 0;
    for (size_t i : overflowed) rerun = std::max(rerun, counts[i]);
    buffers_.rerun_capacity = rerun;
    const size_t per_ray = static_cast<size_t>(rerun) * sizeof(FloatPathPoint);
    if (per_ray > max_alloc_)
      throw Error("OpenCL: a path of " + std::to_string(rerun) + " points (" +
                  std::to_string(per_ray) + " bytes) does not fit one buffer of " + device_name_ +
                  " (" + std::to_string(max_alloc_) +
                  " bytes at most); lower --max-steps or trace it with --device cpu");
    const size_t chunk = std::max<size_t>(1, budget / per_ray);
    for (size_t first = 0; first < overflowed.size(); first += chunk) {
      const size_t last = std::min(overflowed.size(), first + chunk);
      std::vector<FloatRay> again;
      for (size_t k = first; k < last; ++k) again.push_back(starts[overflowed[k]]);
      std::vector<int> again_counts;
      run_trace(again, max_steps, rerun, again_counts, points, first_point);
      for (size_t k = first; k < last; ++k) {
        const size_t j = k - first;
        if (again_counts[j] != counts[overflowed[k]])
          throw Error("OpenCL: the rerun of a 2D path recorded " + std::to_string(again_counts[j]) +
                      " points, the first walk " + std::to_string(counts[overflowed[k]]) +
                      " (the device is not deterministic)");
        store(paths[walked[overflowed[k]]], again[j], &points[first_point[j]], again_counts[j]);
      }
    }
    return paths;
  }

  void set_path_capacity(int points) override { path_capacity_ = std::max(points, 0); }
  SurfacePathBuffers last_path_buffers() const override { return buffers_; }

  std::string description() const override { return "OpenCL " + device_name_ + " (float)"; }

 private:
  void build_program(cl_device_id device) {
    // Correctly rounded division and sqrt, as on the host (OpenCL's float default allows 2.5 ulp).
    program_ = opencl::build_kernel_program(
        context_, device, "walk2d.cl", embedded_walk2d_kernel_source(),
        "-DSM_REAL=float -cl-fp32-correctly-rounded-divide-sqrt", "2D walk kernel");
  }

  // The arguments sm2_walk_rays and sm2_trace_rays begin with: the mesh, then the rays.
  opencl::KernelArgs walk_args(cl_kernel kernel, cl_mem rays, cl_int count, cl_int steps,
                               cl_int model) const {
    opencl::KernelArgs args(kernel);
    args(triangles_)(smooth_)(triangle_count_)(rays)(count)(steps)(model);
    return args;
  }

  // Walks `rays` in place with sm2_trace_rays, each with room for `capacity` points: counts
  // gets each path's point count, points the points kept (those that fit), ray after ray, ray i's
  // from first_point[i].
  void run_trace(std::vector<FloatRay>& rays, int max_steps, int capacity, std::vector<int>& counts,
                 std::vector<FloatPathPoint>& points, std::vector<size_t>& first_point) {
    counts.assign(rays.size(), 0);
    const size_t room = rays.size() * static_cast<size_t>(capacity);
    cl_int status = CL_SUCCESS;
    cl_mem ray_buffer = clCreateBuffer(context_, CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR,
                                       rays.size() * sizeof(FloatRay), rays.data(), &status);
    check(status, "clCreateBuffer(path rays)");
    cl_mem point_buffer = clCreateBuffer(context_, CL_MEM_WRITE_ONLY | CL_MEM_ALLOC_HOST_PTR,
                                         room * sizeof(FloatPathPoint), nullptr, &status);
    if (status != CL_SUCCESS) clReleaseMemObject(ray_buffer);
    check(status, "clCreateBuffer(path points, " + std::to_string(room * sizeof(FloatPathPoint)) +
                      " bytes)");
    cl_mem count_buffer =
        clCreateBuffer(context_, CL_MEM_WRITE_ONLY, rays.size() * sizeof(cl_int), nullptr, &status);
    if (status != CL_SUCCESS) {
      clReleaseMemObject(ray_buffer);
      clReleaseMemObject(point_buffer);
    }
    check(status, "clCreateBuffer(path counts)");
    const cl_int count = static_cast<cl_int>(rays.size());
    const cl_int steps = max_steps;
    const cl_int model = kernel_geodesics_2d(walker_.geodesics());
    const cl_int room_per_ray = capacity;
    status = walk_args(trace_kernel_, ray_buffer, count, steps,
                       model)(point_buffer)(room_per_ray)(count_buffer)
                 .status();
    const size_t global = rays.size();
    if (status == CL_SUCCESS)
      status = clEnqueueNDRangeKernel(queue_, trace_kernel_, 1, nullptr, &global, nullptr, 0,
                                      nullptr, nullptr);
    if (status == CL_SUCCESS)
      status = clEnqueueReadBuffer(queue_, ray_buffer, CL_TRUE, 0, rays.size() * sizeof(FloatRay),
                                   rays.data(), 0, nullptr, nullptr);
    if (status == CL_SUCCESS)
      status = clEnqueueReadBuffer(queue_, count_buffer, CL_TRUE, 0, rays.size() * sizeof(cl_int),
                                   counts.data(), 0, nullptr, nullptr);
    // Only the recorded points come back: the buffer is mapped (no copy on a CPU device) and each
    // ray's points are copied out, not the whole buffer with its unused room.
    if (status == CL_SUCCESS) {
      const size_t bytes = room * sizeof(FloatPathPoint);
      void* mapped = clEnqueueMapBuffer(queue_, point_buffer, CL_TRUE, CL_MAP_READ, 0, bytes, 0,
                                        nullptr, nullptr, &status);
      if (status == CL_SUCCESS) {
        const FloatPathPoint* device_points = static_cast<const FloatPathPoint*>(mapped);
        first_point.assign(rays.size() + 1, 0);
        for (size_t i = 0; i < rays.size(); ++i)
          first_point[i + 1] =
              first_point[i] + static_cast<size_t>(std::min(std::max(counts[i], 0), capacity));
        points.resize(first_point.back());
        for (size_t i = 0; i < rays.size(); ++i) {
          const FloatPathPoint* from = device_points + i * static_cast<size_t>(capacity);
          std::copy(from, from + (first_point[i + 1] - first_point[i]),
                    points.begin() + static_cast<std::ptrdiff_t>(first_point[i]));
        }
        status = clEnqueueUnmapMemObject(queue_, point_buffer, mapped, 0, nullptr, nullptr);
        if (status == CL_SUCCESS) status = clFinish(queue_);
      }
    }
    clReleaseMemObject(ray_buffer);
    clReleaseMemObject(point_buffer);
    clReleaseMemObject(count_buffer);
    check(status, "running sm2_trace_rays");
  }

  // One ray's recorded path (count points, all of which fit) and its end, in double.
  void store(SurfacePath& path, const FloatRay& end, const FloatPathPoint* points, int count) {
    path.points.resize(static_cast<size_t>(count));
    path.lengths.resize(static_cast<size_t>(count));
    for (int k = 0; k < count; ++k) {
      path.points[k] =
          SurfacePoint{points[k].triangle, {points[k].b[0], points[k].b[1], points[k].b[2]}};
      path.lengths[k] = points[k].length;
    }
    path.hit = surface_hit(walker_, double_state(end));
  }

  // The device must lay Sm2Triangle and Sm2Ray out exactly as the host's float build does.
  void check_layout() {
    cl_int status = CL_SUCCESS;
    cl_kernel layout = clCreateKernel(program_, "sm2_layout", &status);
    check(status, "clCreateKernel(sm2_layout)");
    constexpr int kFields = 10;
    cl_mem out =
        clCreateBuffer(context_, CL_MEM_WRITE_ONLY, kFields * sizeof(cl_int), nullptr, &status);
    if (status != CL_SUCCESS) clReleaseKernel(layout);
    check(status, "clCreateBuffer(sm2_layout)");
    cl_int sizes[kFields] = {};
    status = clSetKernelArg(layout, 0, sizeof(cl_mem), &out);
    const size_t one = 1;
    if (status == CL_SUCCESS)
      status =
          clEnqueueNDRangeKernel(queue_, layout, 1, nullptr, &one, nullptr, 0, nullptr, nullptr);
    if (status == CL_SUCCESS)
      status =
          clEnqueueReadBuffer(queue_, out, CL_TRUE, 0, sizeof sizes, sizes, 0, nullptr, nullptr);
    clReleaseMemObject(out);
    clReleaseKernel(layout);
    check(status, "running sm2_layout");
    const cl_int expected[kFields] = {static_cast<cl_int>(sizeof(FloatTriangle)),
                                      static_cast<cl_int>(offsetof(FloatTriangle, boundary)),
                                      static_cast<cl_int>(sizeof(FloatRay)),
                                      static_cast<cl_int>(offsetof(FloatRay, crossings)),
                                      static_cast<cl_int>(offsetof(FloatRay, max_length)),
                                      static_cast<cl_int>(sizeof(FloatSmooth)),
                                      static_cast<cl_int>(offsetof(FloatSmooth, hinge_sin)),
                                      static_cast<cl_int>(offsetof(FloatSmooth, smooth)),
                                      static_cast<cl_int>(sizeof(FloatPathPoint)),
                                      static_cast<cl_int>(offsetof(FloatPathPoint, length))};
    for (int n = 0; n < kFields; ++n)
      if (sizes[n] != expected[n])
        throw Error("OpenCL: device " + device_name_ +
                    " lays out the 2D walk records differently from the host (field " +
                    std::to_string(n) + ": " + std::to_string(sizes[n]) + " vs " +
                    std::to_string(expected[n]) + " bytes)");
  }

  const SurfaceWalker& walker_;
  std::string device_name_;
  cl_context context_ = nullptr;
  cl_command_queue queue_ = nullptr;
  cl_program program_ = nullptr;
  cl_kernel kernel_ = nullptr;
  cl_kernel trace_kernel_ = nullptr;
  size_t max_alloc_ = 0;
  int path_capacity_ = 0;
  SurfacePathBuffers buffers_;
  cl_mem triangles_ = nullptr;
  cl_mem smooth_ = nullptr;
  cl_int triangle_count_ = 0;
};

}  // namespace

std::unique_ptr<SurfaceRayWalker> make_opencl_surface_ray_walker(const SurfaceWalker& walker,
                                                                 int platform, int device) {
  cl_uint platform_count = 0;
  if (clGetPlatformIDs(0, nullptr, &platform_count) != CL_SUCCESS || platform_count == 0)
    throw Error("OpenCL: no OpenCL platform is installed");
  std::vector<cl_platform_id> platforms(platform_count);
  check(clGetPlatformIDs(platform_count, platforms.data(), nullptr), "clGetPlatformIDs");
  if (platform < 0 || static_cast<cl_uint>(platform) >= platform_count)
    throw Error("OpenCL: no platform " + std::to_string(platform) + " (there are " +
                    std::to_string(platform_count) + ")",
                ErrorKind::kUsage);
  cl_uint device_count = 0;
  if (clGetDeviceIDs(platforms[platform], CL_DEVICE_TYPE_ALL, 0, nullptr, &device_count) !=
      CL_SUCCESS)
    device_count = 0;
  if (device < 0 || static_cast<cl_uint>(device) >= device_count)
    throw Error("OpenCL: platform " + std::to_string(platform) + " has no device " +
                    std::to_string(device) + " (it has " + std::to_string(device_count) + ")",
                ErrorKind::kUsage);
  std::vector<cl_device_id> devices(device_count);
  check(clGetDeviceIDs(platforms[platform], CL_DEVICE_TYPE_ALL, device_count, devices.data(),
                       nullptr),
        "clGetDeviceIDs");
  return std::make_unique<OpenClSurfaceRayWalker>(walker, platforms[platform], devices[device]);
}

}  // namespace spacemesh
