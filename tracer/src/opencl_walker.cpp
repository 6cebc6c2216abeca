// The OpenCL host: builds walk.cl (embedded at build time, or from SPACEMESH_KERNEL_DIR for
// kernel development), uploads the packed bases once and walks rays in chunks.
#ifndef CL_TARGET_OPENCL_VERSION
#define CL_TARGET_OPENCL_VERSION 120
#endif
#include <CL/cl.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>

#include "kernel_buffers.h"
#include "opencl_program.h"
#include "spacemesh/tracer/walker.h"
#include "spacemesh/util/error.h"

namespace spacemesh {
namespace {

using opencl::build_kernel_program;
using opencl::check;
using opencl::device_string;
using opencl::KernelArgs;
using opencl::make_read_buffer;

std::vector<cl_platform_id> platforms() {
  cl_uint count = 0;
  // No ICD or no platform registered reads as "no OpenCL here", not as an error.
  if (clGetPlatformIDs(0, nullptr, &count) != CL_SUCCESS || count == 0) return {};
  std::vector<cl_platform_id> ids(count);
  if (clGetPlatformIDs(count, ids.data(), nullptr) != CL_SUCCESS) return {};
  return ids;
}

std::vector<cl_device_id> devices(cl_platform_id platform) {
  cl_uint count = 0;
  if (clGetDeviceIDs(platform, CL_DEVICE_TYPE_ALL, 0, nullptr, &count) != CL_SUCCESS || count == 0)
    return {};
  std::vector<cl_device_id> ids(count);
  if (clGetDeviceIDs(platform, CL_DEVICE_TYPE_ALL, count, ids.data(), nullptr) != CL_SUCCESS)
    return {};
  return ids;
}

std::string platform_string(cl_platform_id id, cl_platform_info what) {
  size_t size = 0;
  clGetPlatformInfo(id, what, 0, nullptr, &size);
  std::string s(size, '\0');
  clGetPlatformInfo(id, what, size, s.data(), nullptr);
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

bool device_has_fp64(cl_device_id id) {
  return device_string(id, CL_DEVICE_EXTENSIONS).find("cl_khr_fp64") != std::string::npos;
}

template <typename K>
class OpenClWalker : public Walker {
 public:
  OpenClWalker(const PackedMesh& mesh, cl_platform_id platform, cl_device_id device,
               const std::string& device_name, bool use_double, size_t work_group_size,
               GeodesicModel model, int rays_in_flight, WalkLayout layout)
      : device_name_(device_name),
        use_double_(use_double),
        local_size_(work_group_size),
        model_(model),
        layout_(layout),
        // The compact entry walks one ray per work-item (the lanes kernel reads the bases).
        rays_in_flight_(layout == WalkLayout::kCompact ? 1 : rays_in_flight) {
    require_layout_supports(layout, model);
    cl_int status = CL_SUCCESS;
    const cl_context_properties properties[] = {
        CL_CONTEXT_PLATFORM, reinterpret_cast<cl_context_properties>(platform), 0};
    context_ = clCreateContext(properties, 1, &device, nullptr, nullptr, &status);
    check(status, "clCreateContext");
    queue_ = clCreateCommandQueue(context_, device, 0, &status);
    check(status, "clCreateCommandQueue");
    build_program(device);
    const bool compact = layout == WalkLayout::kCompact;
    const char* entry = compact                                    ? "sm_walk_rays_compact"
                        : model == GeodesicModel::kFlat            ? "sm_walk_rays"
                        : model == GeodesicModel::kSmoothQuadratic ? "sm_walk_rays_quadratic"
                        : model == GeodesicModel::kConnection      ? "sm_walk_rays_connection"
                                                                   : "sm_walk_rays_model";
    walk_kernel_ = clCreateKernel(program_, entry, &status);
    check(status, std::string("clCreateKernel(") + entry + ")");
    // The lanes kernel has no connection step: that model walks one ray per work-item.
    if (rays_in_flight_ > 1 && model != GeodesicModel::kConnection) {
      lanes_kernel_ = clCreateKernel(program_, "sm_walk_rays_lanes", &status);
      check(status, "clCreateKernel(sm_walk_rays_lanes)");
    }
    check_layout();
    if (model == GeodesicModel::kConnection) {
      check_connection_layout();
      connection_ = make_read_buffer(context_, kernel_connection<K>(mesh), "connection");
    } else if (model == GeodesicModel::kSmoothQuadratic) {
      check_smooth_quadratic_layout();
      quadratic_ = make_read_buffer(context_, kernel_smooth_quadratic<K>(mesh), "smooth_quadratic");
    } else if (model != GeodesicModel::kFlat) {
      check_smooth_layout();
      smooth_ = make_read_buffer(context_, kernel_smooth<K>(mesh), "smooth");
    }

    base_count_ = static_cast<cl_int>(mesh.bases.size());
    if (compact) {
      // One record per tet instead of the twelve bases (walk_compact.h); kernel_compact refuses a
      // mesh whose face links the records cannot hold.
      check_compact_layout();
      bases_ = make_read_buffer(context_, kernel_compact<K>(mesh), "compact");
    } else {
      bases_ = make_read_buffer(context_, kernel_bases<K>(mesh), "bases");
    }
    const std::vector<cl_int> face_boundary(mesh.face_boundary.begin(), mesh.face_boundary.end());
    face_boundary_ = make_read_buffer(context_, face_boundary, "face_boundary");
  }

  ~OpenClWalker() override {
    if (bases_) clReleaseMemObject(bases_);
    if (face_boundary_) clReleaseMemObject(face_boundary_);
    if (smooth_) clReleaseMemObject(smooth_);
    if (quadratic_) clReleaseMemObject(quadratic_);
    if (connection_) clReleaseMemObject(connection_);
    release_objects();
    if (objects_kernel_) clReleaseKernel(objects_kernel_);
    if (walk_kernel_) clReleaseKernel(walk_kernel_);
    if (lanes_kernel_) clReleaseKernel(lanes_kernel_);
    if (program_) clReleaseProgram(program_);
    if (queue_) clReleaseCommandQueue(queue_);
    if (context_) clReleaseContext(context_);
  }

  void walk_into(const RayStart* rays, size_t ray_total, int32_t max_steps, RayHit* hits,
                 const ProgressCallback& progress) override {
    constexpr size_t kChunk = size_t{1} << 16;  // rays per launch: a progress report each
    std::vector<typename K::sm_ray_start> starts;
    std::vector<typename K::sm_ray_hit> results;
    for (size_t first = 0; first < ray_total; first += kChunk) {
      const size_t count = std::min(kChunk, ray_total - first);
      starts.resize(count);
      results.resize(count);
      for (size_t n = 0; n < count; ++n) starts[n] = to_kernel_start<K>(rays[first + n]);
      cl_mem start_buffer = make_read_buffer(context_, starts, "rays");
      cl_int status = CL_SUCCESS;
      cl_mem hit_buffer =
          clCreateBuffer(context_, CL_MEM_WRITE_ONLY, count * sizeof(results[0]), nullptr, &status);
      if (status != CL_SUCCESS) clReleaseMemObject(start_buffer);
      check(status, "clCreateBuffer(hits)");
      const cl_int ray_count = static_cast<cl_int>(count);
      const cl_int steps = max_steps;
      const cl_int model_code = kernel_model(model_);
      cl_kernel kernel = walk_kernel_;
      // Work-items, each walking `per_item` rays (several in flight with the lanes kernel).
      size_t items = count;
      if (object_count_ == 0 && lanes_kernel_) {
        // sm_walk_rays_lanes: the model entry's arguments with the quadratic records after the
        // smooth ones (each null where the model has none), then the lanes and the rays per
        // work-item.
        const cl_int lanes = rays_in_flight_;
        const cl_int per_item = lanes * kOpenClRaysPerLane;
        items = (count + static_cast<size_t>(per_item) - 1) / static_cast<size_t>(per_item);
        kernel = lanes_kernel_;
        status =
            KernelArgs(kernel)(bases_)(
                smooth_)(quadratic_)(face_boundary_)(base_count_)(start_buffer)(hit_buffer)(ray_count)(steps)(model_code)(lanes)(per_item)
                .status();
      } else if (object_count_ > 0) {
        // sm_walk_rays_objects: the model entry's arguments with the quadratic records after the
        // smooth ones (each null where the model has none) and the four object buffers after the
        // base count.
        kernel = objects_kernel_;
        status =
            KernelArgs(kernel)(bases_)(
                smooth_)(quadratic_)(face_boundary_)(base_count_)(objects_)(tet_start_)(tet_objects_)(tet_chart_)(start_buffer)(hit_buffer)(ray_count)(steps)(model_code)
                .status();
      } else {
        // The model entry takes the smooth records after the bases and the model code last; the
        // quadratic entry takes its records there and no model code.
        // The connection entry takes its records likewise. The compact entry takes the flat
        // entry's arguments, its records (held in bases_) first.
        const bool quadratic = model_ == GeodesicModel::kSmoothQuadratic;
        const bool connection = model_ == GeodesicModel::kConnection;
        const bool flat = model_ == GeodesicModel::kFlat;
        KernelArgs args(walk_kernel_);
        args(bases_);
        if (!flat) args(quadratic ? quadratic_ : connection ? connection_ : smooth_);
        args(face_boundary_)(base_count_)(start_buffer)(hit_buffer)(ray_count)(steps);
        if (!flat && !quadratic && !connection) args(model_code);
        status = args.status();
      }
      // A work-group size of 0 leaves the choice to the implementation; with one, the global
      // size is rounded up to a whole number of groups (the kernel skips ids >= ray_count).
      const size_t local = local_size_;
      const size_t global = local ? (items + local - 1) / local * local : items;
      if (status == CL_SUCCESS)
        status = clEnqueueNDRangeKernel(queue_, kernel, 1, nullptr, &global,
                                        local ? &local : nullptr, 0, nullptr, nullptr);
      if (status == CL_SUCCESS)
        status = clEnqueueReadBuffer(queue_, hit_buffer, CL_TRUE, 0, count * sizeof(results[0]),
                                     results.data(), 0, nullptr, nullptr);
      clReleaseMemObject(start_buffer);
      clReleaseMemObject(hit_buffer);
      check(status, "running sm_walk_rays");
      for (size_t n = 0; n < count; ++n) hits[first + n] = from_kernel_hit(results[n]);
      if (progress) progress(first + count, ray_total);
    }
  }

  void set_objects(std::shared_ptr<const ObjectIndex> index) override {
    require_object_index(index.get(), static_cast<size_t>(base_count_) / kBasesPerTet);
    release_objects();
    if (!index || index->empty()) return;
    if (layout_ == WalkLayout::kCompact)
      throw Error("objects: the compact layout walks no objects (layout compact); use layout bases",
                  ErrorKind::kUsage);
    // As on the CPU walkers: walk_objects.h has no connection step.
    if (model_ == GeodesicModel::kConnection)
      throw Error("geodesics: connection does not walk scenes with objects yet", ErrorKind::kUsage);
    const auto records = kernel_objects<K>(*index);
    if (!objects_kernel_) {
      cl_int status = CL_SUCCESS;
      objects_kernel_ = clCreateKernel(program_, "sm_walk_rays_objects", &status);
      check(status, "clCreateKernel(sm_walk_rays_objects)");
      check_objects_layout();
    }
    auto upload = [&](const void* data, size_t bytes, const char* what) {
      return make_read_buffer(context_, data, bytes, what);
    };
    objects_ = upload(records->objects.data(),
                      records->objects.size() * sizeof(records->objects[0]), "objects");
    tet_start_ =
        upload(records->tet_start.data(), records->tet_start.size() * sizeof(cl_int), "tet_start");
    // A buffer may not be empty; a scene whose objects reach no tet still gets one entry.
    const cl_int none = 0;
    tet_objects_ = records->tet_objects.empty()
                       ? upload(&none, sizeof none, "tet_objects")
                       : upload(records->tet_objects.data(),
                                records->tet_objects.size() * sizeof(cl_int), "tet_objects");
    tet_chart_ = upload(records->tet_chart.data(),
                        records->tet_chart.size() * sizeof(records->tet_chart[0]), "tet_chart");
    object_count_ = static_cast<cl_int>(records->objects.size());
  }

  std::string description() const override {
    return "OpenCL " + device_name_ + " (" + (use_double_ ? "double" : "float") +
           (rays_in_flight_ > 1 ? ", " + std::to_string(rays_in_flight_) + " rays in flight"
                                : std::string()) +
           model_suffix(model_) + (layout_ == WalkLayout::kCompact ? ", compact layout" : "") + ")";
  }

 private:
  void build_program(cl_device_id device) {
    // Correctly rounded division and sqrt, as on the host (OpenCL's float default allows 2.5 ulp).
    program_ =
        build_kernel_program(context_, device, "walk.cl", embedded_walk_kernel_source(),
                             use_double_ ? "-DSM_REAL=double -DSM_USE_DOUBLE"
                                         : "-DSM_REAL=float -cl-fp32-correctly-rounded-divide-sqrt",
                             "walk kernel");
  }

  // Runs the one-work-item layout kernel `name`, which writes `fields` ints.
  std::vector<cl_int> device_layout(const char* name, size_t fields) {
    cl_int status = CL_SUCCESS;
    cl_kernel layout = clCreateKernel(program_, name, &status);
    check(status, std::string("clCreateKernel(") + name + ")");
    cl_mem out =
        clCreateBuffer(context_, CL_MEM_WRITE_ONLY, fields * sizeof(cl_int), nullptr, &status);
    if (status != CL_SUCCESS) clReleaseKernel(layout);
    check(status, "clCreateBuffer(layout)");
    std::vector<cl_int> values(fields, 0);
    const size_t one = 1;
    status = KernelArgs(layout)(out).status();
    if (status == CL_SUCCESS)
      status =
          clEnqueueNDRangeKernel(queue_, layout, 1, nullptr, &one, nullptr, 0, nullptr, nullptr);
    if (status == CL_SUCCESS)
      status = clEnqueueReadBuffer(queue_, out, CL_TRUE, 0, fields * sizeof(cl_int), values.data(),
                                   0, nullptr, nullptr);
    clReleaseMemObject(out);
    clReleaseKernel(layout);
    check(status, std::string("running ") + name);
    return values;
  }

  // The device must lay each record out exactly as the host does: the layout kernel `name`
  // (walk.cl's sm_layout*) reports the sizes and offsets `host` holds, or Error names `records`
  // and the first field that differs.
  void require_same_layout(const char* name, const std::vector<cl_int>& host, const char* records) {
    const std::vector<cl_int> device = device_layout(name, host.size());
    for (size_t n = 0; n < host.size(); ++n)
      if (device[n] != host[n])
        throw Error("OpenCL: device " + device_name_ + " lays out the " + records +
                    " differently from the host (field " + std::to_string(n) + ": " +
                    std::to_string(device[n]) + " vs " + std::to_string(host[n]) + " bytes)");
  }

  template <typename T>
  static cl_int size_of() {
    return static_cast<cl_int>(sizeof(T));
  }

  // The shared ray and base structs (sm_layout).
  void check_layout() {
    using Base = typename K::sm_base;
    using Hit = typename K::sm_ray_hit;
    require_same_layout(
        "sm_layout",
        {size_of<Base>(), size_of<typename K::sm_ray_start>(), size_of<Hit>(),
         static_cast<cl_int>(offsetof(Base, cpair)), static_cast<cl_int>(offsetof(Hit, steps)),
         static_cast<cl_int>(offsetof(Hit, du))},
        "kernel structs");
  }

  // The compact records (walk_compact_host.h static_asserts the host's size).
  void check_compact_layout() {
    using Record = typename K::sm_tet_compact;
    require_same_layout("sm_layout_compact",
                        {size_of<Record>(), static_cast<cl_int>(offsetof(Record, inv_two_area)),
                         static_cast<cl_int>(offsetof(Record, cpair0))},
                        "compact records");
  }

  // The object records and the per-tet chart maps.
  void check_objects_layout() {
    using Object = typename K::sm_object;
    require_same_layout("sm_layout_objects",
                        {size_of<Object>(), static_cast<cl_int>(offsetof(Object, shape)),
                         size_of<typename K::sm_tet_chart>()},
                        "object records");
  }

  // The connection records (one size: every field is SM_REAL).
  void check_connection_layout() {
    require_same_layout("sm_layout_connection", {size_of<typename K::sm_tet_connection>()},
                        "connection records");
  }

  void check_smooth_quadratic_layout() {
    using Record = typename K::sm_tet_smooth_quadratic;
    require_same_layout("sm_layout_smooth_quadratic",
                        {size_of<Record>(), static_cast<cl_int>(offsetof(Record, tangent)),
                         static_cast<cl_int>(offsetof(Record, hinge_cos)),
                         static_cast<cl_int>(offsetof(Record, hinge_sin)),
                         static_cast<cl_int>(offsetof(Record, carry))},
                        "smooth-quadratic records");
  }

  void check_smooth_layout() {
    using Record = typename K::sm_tet_smooth;
    require_same_layout("sm_layout_smooth",
                        {size_of<Record>(), static_cast<cl_int>(offsetof(Record, hinge_sin)),
                         static_cast<cl_int>(offsetof(Record, carry))},
                        "smooth records");
  }

  void release_objects() {
    for (cl_mem* buffer : {&objects_, &tet_start_, &tet_objects_, &tet_chart_})
      if (*buffer) {
        clReleaseMemObject(*buffer);
        *buffer = nullptr;
      }
    object_count_ = 0;
  }

  std::string device_name_;
  bool use_double_;
  cl_context context_ = nullptr;
  cl_command_queue queue_ = nullptr;
  cl_program program_ = nullptr;
  cl_kernel walk_kernel_ = nullptr;
  cl_kernel lanes_kernel_ = nullptr;  // sm_walk_rays_lanes, built when rays_in_flight_ > 1
  cl_mem bases_ = nullptr;  // sm_base records, or sm_tet_compact ones in the compact layout
  cl_mem face_boundary_ = nullptr;
  cl_mem smooth_ = nullptr;             // sm_tet_smooth records (smooth, smooth-unlifted)
  cl_mem quadratic_ = nullptr;          // sm_tet_smooth_quadratic records (smooth-quadratic)
  cl_mem connection_ = nullptr;         // sm_tet_connection records (connection)
  cl_kernel objects_kernel_ = nullptr;  // built on the first set_objects
  cl_mem objects_ = nullptr, tet_start_ = nullptr, tet_objects_ = nullptr, tet_chart_ = nullptr;
  cl_int object_count_ = 0;
  cl_int base_count_ = 0;
  size_t local_size_ = 0;
  GeodesicModel model_ = GeodesicModel::kFlat;
  WalkLayout layout_ = WalkLayout::kBases;  // kCompact: bases_ holds sm_tet_compact records
  int rays_in_flight_ = 1;
};

bool is_cpu_device(cl_device_id id) {
  cl_device_type type = 0;
  clGetDeviceInfo(id, CL_DEVICE_TYPE, sizeof type, &type, nullptr);
  return (type & CL_DEVICE_TYPE_CPU) != 0;
}

}  // namespace

std::vector<OpenClDeviceInfo> list_opencl_devices() {
  std::vector<OpenClDeviceInfo> result;
  const auto platform_ids = platforms();
  for (size_t p = 0; p < platform_ids.size(); ++p) {
    const auto device_ids = devices(platform_ids[p]);
    for (size_t d = 0; d < device_ids.size(); ++d)
      result.push_back({static_cast<int>(p), static_cast<int>(d),
                        platform_string(platform_ids[p], CL_PLATFORM_NAME),
                        device_string(device_ids[d], CL_DEVICE_NAME),
                        device_has_fp64(device_ids[d])});
  }
  return result;
}

std::unique_ptr<Walker> make_opencl_walker(const PackedMesh& mesh, int platform, int device,
                                           Precision precision,
                                           std::optional<size_t> work_group_size,
                                           GeodesicModel geodesics, int rays_in_flight,
                                           WalkLayout layout) {
  require_layout_supports(layout, geodesics);
  if (rays_in_flight < 0 || rays_in_flight > kMaxOpenClRaysInFlight)
    throw Error("rays_in_flight must be 0 (the default) to " +
                std::to_string(kMaxOpenClRaysInFlight) + ", not " + std::to_string(rays_in_flight));
  const auto platform_ids = platforms();
  if (platform_ids.empty()) throw Error("OpenCL: no OpenCL platform is installed");
  if (platform < 0 || static_cast<size_t>(platform) >= platform_ids.size())
    throw Error("OpenCL: no platform " + std::to_string(platform) + " (there are " +
                    std::to_string(platform_ids.size()) + ")",
                ErrorKind::kUsage);
  const auto device_ids = devices(platform_ids[platform]);
  if (device < 0 || static_cast<size_t>(device) >= device_ids.size())
    throw Error("OpenCL: platform " + std::to_string(platform) + " has no device " +
                    std::to_string(device) + " (it has " + std::to_string(device_ids.size()) + ")",
                ErrorKind::kUsage);
  const cl_device_id id = device_ids[device];
  const std::string name = device_string(id, CL_DEVICE_NAME);
  size_t local = kDefaultWorkGroupSize;
  if (work_group_size) {
    local = *work_group_size;
  } else if (const char* text = std::getenv("SPACEMESH_OPENCL_LOCAL_SIZE"); text && *text) {
    char* end = nullptr;
    const long value = std::strtol(text, &end, 10);
    if (*end != '\0' || value < 0 || value > 4096)
      throw Error(std::string("SPACEMESH_OPENCL_LOCAL_SIZE must be a whole number 0..4096, not '") +
                  text + "'");
    local = static_cast<size_t>(value);
  }
  if (rays_in_flight == 0) {
    if (const char* text = std::getenv("SPACEMESH_OPENCL_RAYS_IN_FLIGHT"); text && *text) {
      char* end = nullptr;
      const long value = std::strtol(text, &end, 10);
      if (*end != '\0' || value < 1 || value > kMaxOpenClRaysInFlight)
        throw Error(std::string("SPACEMESH_OPENCL_RAYS_IN_FLIGHT must be a whole number 1..") +
                    std::to_string(kMaxOpenClRaysInFlight) + ", not '" + text + "'");
      rays_in_flight = static_cast<int>(value);
    } else {
      // A GPU hides latency with more work-items; fewer, longer ones only cost it occupancy.
      rays_in_flight = !is_cpu_device(id)                  ? 1
                       : geodesics == GeodesicModel::kFlat ? kDefaultOpenClCpuRaysInFlight
                                                           : kDefaultOpenClCpuSmoothRaysInFlight;
    }
  }
  if (precision == Precision::kDouble) {
    if (!device_has_fp64(id))
      throw Error("OpenCL: device " + name + " has no cl_khr_fp64; use precision float");
    return std::make_unique<OpenClWalker<KernelDouble>>(
        mesh, platform_ids[platform], id, name, true, local, geodesics, rays_in_flight, layout);
  }
  return std::make_unique<OpenClWalker<KernelFloat>>(mesh, platform_ids[platform], id, name, false,
                                                     local, geodesics, rays_in_flight, layout);
}

}  // namespace spacemesh
