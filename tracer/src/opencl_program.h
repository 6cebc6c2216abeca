// Internal: the small pieces every OpenCL host call of the walker repeats (opencl_walker.cpp):
// the status check, a read-only device copy of host data, and a kernel's arguments set in order.
// Include after <CL/cl.h> with CL_TARGET_OPENCL_VERSION defined.
#pragma once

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
