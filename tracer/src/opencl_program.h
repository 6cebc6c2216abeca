// Internal: the small pieces every OpenCL host call of the walkers repeats (opencl_walker.cpp,
// opencl_walker2d.cpp): the status check, device strings, building a kernel program, a read-only
// device copy of host data, and a kernel's arguments set in order.
// Include after <CL/cl.h> with CL_TARGET_OPENCL_VERSION defined.
#pragma once

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <type_traits>
#include <vector>

#include "spacemesh/util/error.h"

namespace spacemesh::opencl {

// Error "OpenCL: <what> failed with error <status>" unless status is CL_SUCCESS.
inline void check(cl_int status, const std::string& what) {
  if (status != CL_SUCCESS)
    throw Error("OpenCL: " + what + " failed with error " + std::to_string(status));
}

// A device's info string (CL_DEVICE_NAME, CL_DEVICE_EXTENSIONS, ...), without its trailing NUL.
inline std::string device_string(cl_device_id id, cl_device_info what) {
  size_t size = 0;
  clGetDeviceInfo(id, what, 0, nullptr, &size);
  std::string s(size, '\0');
  clGetDeviceInfo(id, what, size, s.data(), nullptr);
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

// Builds the kernel program of `file` (walk.cl, walk2d.cl) for `device`: from
// $SPACEMESH_KERNEL_DIR/<file> when that is set (kernel development: its includes are found
// there too), else from `embedded_source`, the copy compiled into the library. A failed build is
// an Error naming `what` and the options, with the compiler's log.
inline cl_program build_kernel_program(cl_context context, cl_device_id device,
                                       const std::string& file, const std::string& embedded_source,
                                       std::string options, const std::string& what) {
  std::string source;
  if (const char* dir = std::getenv("SPACEMESH_KERNEL_DIR"); dir && *dir) {
    const std::string path = std::string(dir) + "/" + file;
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error("SPACEMESH_KERNEL_DIR: cannot read " + path);
    source.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    options += std::string(" -I ") + dir;
  } else {
    source = embedded_source;
  }
  const char* text = source.c_str();
  const size_t length = source.size();
  cl_int status = CL_SUCCESS;
  cl_program program = clCreateProgramWithSource(context, 1, &text, &length, &status);
  check(status, "clCreateProgramWithSource(" + file + ")");
  status = clBuildProgram(program, 1, &device, options.c_str(), nullptr, nullptr);
  if (status != CL_SUCCESS) {
    size_t size = 0;
    clGetProgramBuildInfo(program, device, CL_PROGRAM_BUILD_LOG, 0, nullptr, &size);
    std::string log(size, '\0');
    clGetProgramBuildInfo(program, device, CL_PROGRAM_BUILD_LOG, size, log.data(), nullptr);
    clReleaseProgram(program);
    throw Error("OpenCL: building the " + what + " failed (error " + std::to_string(status) +
                ", options '" + options + "'). Build log:\n" + log);
  }
  return program;
}

// A read-only buffer holding a copy of `bytes` bytes at `data` (bytes > 0: OpenCL has no empty
// buffers); Error naming clCreateBuffer(<what>) if the device refuses it.
inline cl_mem make_read_buffer(cl_context context, const void* data, size_t bytes,
                               const std::string& what) {
  cl_int status = CL_SUCCESS;
  // COPY_HOST_PTR only reads the host memory; the API takes it as void*.
  cl_mem buffer = clCreateBuffer(context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, bytes,
                                 const_cast<void*>(data), &status);
  check(status, "clCreateBuffer(" + what + ")");
  return buffer;
}

template <typename T>
cl_mem make_read_buffer(cl_context context, const std::vector<T>& values, const std::string& what) {
  return make_read_buffer(context, values.data(), values.size() * sizeof(T), what);
}

// Sets a kernel's arguments from index `first` on, one per call, and keeps the first failing
// status: KernelArgs(kernel)(buffer)(count).status(). Only cl_mem and cl_int go through it,
// which is all the walk kernels take (a size_t would silently pass 8 bytes for a 4-byte int).
class KernelArgs {
 public:
  explicit KernelArgs(cl_kernel kernel, cl_uint first = 0) : kernel_(kernel), index_(first) {}
  template <typename T>
  KernelArgs& operator()(const T& value) {
    static_assert(std::is_same_v<T, cl_mem> || std::is_same_v<T, cl_int>,
                  "walk kernel arguments are buffers or ints");
    const cl_int status = clSetKernelArg(kernel_, index_++, sizeof(T), &value);
    if (status_ == CL_SUCCESS) status_ = status;
    return *this;
  }
  // Skips argument indices (set apart, or left as they are).
  KernelArgs& skip(cl_uint count) {
    index_ += count;
    return *this;
  }
  cl_int status() const { return status_; }

 private:
  cl_kernel kernel_;
  cl_uint index_;
  cl_int status_ = CL_SUCCESS;
};

}  // namespace spacemesh::opencl
