// The OpenCL host of the 2D walk: builds walk2d.cl (embedded at build time, or from
// SPACEMESH_KERNEL_DIR for kernel development) in float, uploads the triangle frames once, and
// walks batches of launched rays in place (start state in, end state out).
#ifndef CL_TARGET_OPENCL_VERSION
#define CL_TARGET_OPENCL_VERSION 120
#endif
#include <CL/cl.h>

#include <cstddef>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "spacemesh/tracer/walker2d.h"
#include "spacemesh/util/error.h"
#include "walker2d_impl.h"

namespace spacemesh {

const std::string& embedded_walk2d_kernel_source();  // generated from walk2d.cl

namespace {

using FloatTriangle = kernel2d_float::Sm2Triangle;
using FloatRay = kernel2d_float::Sm2Ray;
using FloatSmooth = kernel2d_float::Sm2Smooth;

void check(cl_int status, const std::string& what) {
  if (status != CL_SUCCESS)
    throw Error("OpenCL: " + what + " failed with error " + std::to_string(status));
}

std::string device_name(cl_device_id id) {
  size_t size = 0;
  clGetDeviceInfo(id, CL_DEVICE_NAME, 0, nullptr, &size);
  std::string s(size, '\0');
  clGetDeviceInfo(id, CL_DEVICE_NAME, size, s.data(), nullptr);
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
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
    const std::vector<FloatTriangle> triangles = float_triangles(walker.impl());
    triangle_count_ = static_cast<cl_int>(triangles.size());
    triangles_ = clCreateBuffer(context_, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
                                triangles.size() * sizeof(FloatTriangle),
                                const_cast<FloatTriangle*>(triangles.data()), &status);
    check(status, "clCreateBuffer(triangles)");
    const std::vector<FloatSmooth> smooth = float_smooth(walker.impl());
    smooth_ = clCreateBuffer(context_, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
                             smooth.size() * sizeof(FloatSmooth),
                             const_cast<FloatSmooth*>(smooth.data()), &status);
    check(status, "clCreateBuffer(smooth)");
  }

  ~OpenClSurfaceRayWalker() override {
    if (triangles_) clReleaseMemObject(triangles_);
    if (smooth_) clReleaseMemObject(smooth_);
    if (kernel_) clReleaseKernel(kernel_);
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
      const kernel2d_double::Sm2Ray d = surface_kernel_ray(rays[n], max_length);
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
    status = clSetKernelArg(kernel_, 0, sizeof(cl_mem), &triangles_);
    status |= clSetKernelArg(kernel_, 1, sizeof(cl_mem), &smooth_);
    status |= clSetKernelArg(kernel_, 2, sizeof(cl_int), &triangle_count_);
    status |= clSetKernelArg(kernel_, 3, sizeof(cl_mem), &buffer);
    status |= clSetKernelArg(kernel_, 4, sizeof(cl_int), &count);
    status |= clSetKernelArg(kernel_, 5, sizeof(cl_int), &steps);
    status |= clSetKernelArg(kernel_, 6, sizeof(cl_int), &model);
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
      const FloatRay& f = states[i];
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
      hits[walked[i]] = surface_hit(walker_, d);
    }
    return hits;
  }

  std::string description() const override { return "OpenCL " + device_name_ + " (float)"; }

 private:
  void build_program(cl_device_id device) {
    std::string source;
    // Correctly rounded division and sqrt, as on the host (OpenCL's float default allows 2.5 ulp).
    std::string options = "-DSM_REAL=float -cl-fp32-correctly-rounded-divide-sqrt";
    if (const char* dir = std::getenv("SPACEMESH_KERNEL_DIR"); dir && *dir) {
      const std::string path = std::string(dir) + "/walk2d.cl";
      std::ifstream in(path, std::ios::binary);
      if (!in) throw Error("SPACEMESH_KERNEL_DIR: cannot read " + path);
      source.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
      options += std::string(" -I ") + dir;
    } else {
      source = embedded_walk2d_kernel_source();
    }
    const char* text = source.c_str();
    const size_t length = source.size();
    cl_int status = CL_SUCCESS;
    program_ = clCreateProgramWithSource(context_, 1, &text, &length, &status);
    check(status, "clCreateProgramWithSource(walk2d.cl)");
    status = clBuildProgram(program_, 1, &device, options.c_str(), nullptr, nullptr);
    if (status != CL_SUCCESS) {
      size_t size = 0;
      clGetProgramBuildInfo(program_, device, CL_PROGRAM_BUILD_LOG, 0, nullptr, &size);
      std::string log(size, '\0');
      clGetProgramBuildInfo(program_, device, CL_PROGRAM_BUILD_LOG, size, log.data(), nullptr);
      throw Error("OpenCL: building the 2D walk kernel failed (error " + std::to_string(status) +
                  ", options '" + options + "'). Build log:\n" + log);
    }
  }

  // The device must lay Sm2Triangle and Sm2Ray out exactly as the host's float build does.
  void check_layout() {
    cl_int status = CL_SUCCESS;
    cl_kernel layout = clCreateKernel(program_, "sm2_layout", &status);
    check(status, "clCreateKernel(sm2_layout)");
    constexpr int kFields = 8;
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
                                      static_cast<cl_int>(offsetof(FloatSmooth, smooth))};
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
