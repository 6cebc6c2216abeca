// Internal: conversions between the C++ API types and the shared kernel's structs, for either
// host instantiation of walk.h (double or float).
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "spacemesh/meshing/packed_bases.h"
#include "spacemesh/tracer/scene.h"
#include "spacemesh/tracer/smooth.h"
#include "spacemesh/tracer/walker.h"
#include "spacemesh/util/error.h"
#include "spacemesh/util/vec.h"
#include "walk_compact_host.h"
#include "walk_host.h"

namespace spacemesh {

// Namespaces cannot be template arguments, so each instantiation is wrapped in a traits struct.
#define SPACEMESH_KERNEL_TRAITS(TRAITS, NS, REAL)                                                  \
  struct TRAITS {                                                                                  \
    using real = REAL;                                                                             \
    using sm_base = NS::sm_base;                                                                   \
    using sm_ray_start = NS::sm_ray_start;                                                         \
    using sm_ray_hit = NS::sm_ray_hit;                                                             \
    using sm_ray = NS::sm_ray;                                                                     \
    static sm_ray_hit sm_walk_ray(const sm_base* bases, const int32_t* face_boundary,              \
                                  int32_t base_count, sm_ray_start start, int32_t max_steps) {     \
      return NS::sm_walk_ray(bases, face_boundary, base_count, start, max_steps);                  \
    }                                                                                              \
    static void sm_ray_init(sm_ray* ray, sm_ray_start start, int32_t base_count) {                 \
      NS::sm_ray_init(ray, start, base_count);                                                     \
    }                                                                                              \
    static void sm_walk_step(const sm_base* bases, const int32_t* face_boundary, sm_ray* ray) {    \
      NS::sm_walk_step(bases, face_boundary, ray);                                                 \
    }                                                                                              \
    using sm_tet_compact = NS::sm_tet_compact;                                                     \
    static void sm_walk_step_compact(const sm_tet_compact* tets, const int32_t* face_boundary,     \
                                     sm_ray* ray) {                                                \
      NS::sm_walk_step_compact(tets, face_boundary, ray);                                          \
    }                                                                                              \
    static int32_t sm_compact_cpair(const sm_tet_compact* tets, int32_t base) {                    \
      return NS::sm_compact_cpair(tets, base);                                                     \
    }                                                                                              \
    static sm_ray_hit sm_ray_result(const sm_ray* ray) { return NS::sm_ray_result(ray); }          \
    using sm_tet_smooth = NS::sm_tet_smooth;                                                       \
    static sm_ray_hit sm_walk_ray_model(const sm_base* bases, const sm_tet_smooth* smooth,         \
                                        const int32_t* face_boundary, int32_t base_count,          \
                                        sm_ray_start start, int32_t max_steps, int32_t model) {    \
      return NS::sm_walk_ray_model(bases, smooth, face_boundary, base_count, start, max_steps,     \
                                   model);                                                         \
    }                                                                                              \
    static void sm_walk_step_smooth(const sm_base* bases, const sm_tet_smooth* smooth,             \
                                    const int32_t* face_boundary, sm_ray* ray, int32_t model) {    \
      NS::sm_walk_step_smooth(bases, smooth, face_boundary, ray, model);                           \
    }                                                                                              \
    static bool sm_walk_continues(sm_ray* ray, int32_t max_steps) {                                \
      return NS::sm_walk_continues(ray, max_steps) != 0;                                           \
    }                                                                                              \
    using sm_tet_smooth_quadratic = NS::sm_tet_smooth_quadratic;                                   \
    static void sm_walk_step_smooth_quadratic(const sm_base* bases,                                \
                                              const sm_tet_smooth_quadratic* smooth,               \
                                              const int32_t* face_boundary, sm_ray* ray) {         \
      NS::sm_walk_step_smooth_quadratic(bases, smooth, face_boundary, ray);                        \
    }                                                                                              \
    using sm_tet_connection = NS::sm_tet_connection;                                               \
    static void sm_walk_step_connection(const sm_base* bases, const sm_tet_connection* connection, \
                                        const int32_t* face_boundary, sm_ray* ray) {               \
      NS::sm_walk_step_connection(bases, connection, face_boundary, ray);                          \
    }                                                                                              \
    using sm_object = NS::sm_object;                                                               \
    using sm_tet_chart = NS::sm_tet_chart;                                                         \
    static void sm_walk_step_objects(const sm_base* bases, const sm_tet_smooth* smooth,            \
                                     const sm_tet_smooth_quadratic* quadratic,                     \
                                     const int32_t* face_boundary, const sm_object* objects,       \
                                     const int32_t* tet_start, const int32_t* tet_objects,         \
                                     const sm_tet_chart* tet_chart, sm_ray* ray, int32_t model) {  \
      NS::sm_walk_step_objects(bases, smooth, quadratic, face_boundary, objects, tet_start,        \
                               tet_objects, tet_chart, ray, model);                                \
    }                                                                                              \
  };
SPACEMESH_KERNEL_TRAITS(KernelDouble, kernel_double, double)
SPACEMESH_KERNEL_TRAITS(KernelFloat, kernel_float, float)
#undef SPACEMESH_KERNEL_TRAITS

template <typename K>
std::vector<typename K::sm_base> kernel_bases(const PackedMesh& mesh) {
  return make_kernel_bases<typename K::sm_base>(mesh.bases);
}

template <typename K>
std::vector<typename K::sm_tet_smooth> kernel_smooth(const PackedMesh& mesh) {
  return make_kernel_smooth<typename K::sm_tet_smooth>(smooth_tets(mesh));
}

// The quadratic-normal records, with the edge-midpoint normals from the mesh's named space
// (exact_chart_normal throws where there is none).
template <typename K>
std::vector<typename K::sm_tet_smooth_quadratic> kernel_smooth_quadratic(const PackedMesh& mesh) {
  bool thread_safe = true;
  const ChartNormal normal = exact_chart_normal(mesh, &thread_safe);
  return make_kernel_smooth_quadratic<typename K::sm_tet_smooth_quadratic>(
      smooth_quadratic_tets(mesh, normal, thread_safe));
}

// The connection records, from the mesh's metric (connection_metric throws where there is none).
template <typename K>
std::vector<typename K::sm_tet_connection> kernel_connection(const PackedMesh& mesh) {
  return make_kernel_connection<typename K::sm_tet_connection>(
      connection_tets(mesh, connection_metric(mesh)));
}

// The kernel's model code (walk_smooth.h's SM_GEODESIC_*).
inline int32_t kernel_model(GeodesicModel model) {
  switch (model) {
    case GeodesicModel::kFlat:
      return SM_GEODESIC_FLAT;
    case GeodesicModel::kSmooth:
      return SM_GEODESIC_SMOOTH;
    case GeodesicModel::kSmoothUnlifted:
      return SM_GEODESIC_SMOOTH_UNLIFTED;
    case GeodesicModel::kSmoothQuadratic:
      return SM_GEODESIC_SMOOTH_QUADRATIC;
    case GeodesicModel::kConnection:
      return SM_GEODESIC_CONNECTION;
  }
  return SM_GEODESIC_FLAT;
}

// A walker description's note of its model: nothing for the flat walk, ", smooth geodesics" etc.
inline std::string model_suffix(GeodesicModel model) {
  if (model == GeodesicModel::kFlat) return "";
  return std::string(", ") + geodesic_model_name(model) + " geodesics";
}

template <typename K>
typename K::sm_ray_start to_kernel_start(const RayStart& ray) {
  return make_kernel_start<typename K::sm_ray_start>(ray);
}

// One status list: the host enum takes the kernel's codes.
static_assert(static_cast<int32_t>(RayStatus::kBoundary) == SM_STATUS_BOUNDARY, "status codes");
static_assert(static_cast<int32_t>(RayStatus::kMaxSteps) == SM_STATUS_MAX_STEPS, "status codes");
static_assert(static_cast<int32_t>(RayStatus::kDegenerate) == SM_STATUS_DEGENERATE, "status codes");
static_assert(static_cast<int32_t>(RayStatus::kObject) == SM_STATUS_OBJECT, "status codes");
static_assert(static_cast<int32_t>(RayStatus::kLength) == SM_STATUS_LENGTH, "status codes");
static_assert(static_cast<int32_t>(RayStatus::kOutside) > SM_STATUS_DEGENERATE &&
                  static_cast<int32_t>(RayStatus::kOutside) != SM_STATUS_OBJECT,
              "kOutside is the host's own code, no kernel code");

template <typename Hit>
RayHit from_kernel_hit(const Hit& hit) {
  RayHit out;
  const bool walked = hit.status == SM_STATUS_BOUNDARY || hit.status == SM_STATUS_MAX_STEPS ||
                      hit.status == SM_STATUS_DEGENERATE || hit.status == SM_STATUS_OBJECT ||
                      hit.status == SM_STATUS_LENGTH;
  out.status = walked ? static_cast<RayStatus>(hit.status) : RayStatus::kDegenerate;
  out.base = hit.base;
  out.position = {static_cast<double>(hit.u), static_cast<double>(hit.v),
                  static_cast<double>(hit.w)};
  out.direction = {static_cast<double>(hit.du), static_cast<double>(hit.dv),
                   static_cast<double>(hit.dw)};
  out.length = static_cast<double>(hit.length);
  out.crossings = hit.crossings;
  out.steps = hit.steps;
  // An object hit carries the object's index in the kernel's boundary field (walk_objects.h).
  const bool object = hit.status == SM_STATUS_OBJECT;
  out.boundary_id = object ? -1 : hit.boundary;
  out.object = object ? hit.boundary : -1;
  return out;
}

// Refuses an object index built for another mesh (the kernel would read past its arrays).
inline void require_object_index(const ObjectIndex* index, size_t tet_count) {
  if (!index || index->empty()) return;
  if (index->tet_start.size() != tet_count + 1 || index->tet_chart.size() != tet_count ||
      index->tet_objects.size() != static_cast<size_t>(index->tet_start.back()))
    throw Error("objects: the object index was built for a mesh of " +
                std::to_string(index->tet_chart.size()) + " tets, not this one of " +
                std::to_string(tet_count));
  for (int32_t id : index->tet_objects)
    if (id < 0 || static_cast<size_t>(id) >= index->objects.size())
      throw Error("objects: the object index names object " + std::to_string(id) + " of " +
                  std::to_string(index->objects.size()));
}

// The objects of a scene in the kernel's records (walk_objects.h), in one precision.
template <typename K>
struct KernelObjects {
  std::vector<typename K::sm_object> objects;
  std::vector<int32_t> tet_start, tet_objects;
  std::vector<typename K::sm_tet_chart> tet_chart;
};
template <typename K>
std::shared_ptr<const KernelObjects<K>> kernel_objects(const ObjectIndex& index) {
  if (index.empty()) return nullptr;
  using R = typename K::real;
  auto out = std::make_shared<KernelObjects<K>>();
  for (const SceneObject& o : index.objects) {
    typename K::sm_object k{};
    double p[16] = {};
    switch (o.shape) {
      case ObjectShape::kSphere:
        k.shape = SM_SHAPE_SPHERE;
        for (int c = 0; c < 3; ++c) p[c] = o.center[c];
        p[3] = o.radius;
        break;
      case ObjectShape::kBox: {
        k.shape = SM_SHAPE_BOX;
        const std::array<Vec3, 3> slabs = object_inverse_axes(o);
        for (int c = 0; c < 3; ++c) {
          p[c] = o.center[c];
          p[3 + c] = o.half_size[c];
          for (int a = 0; a < 3; ++a) p[6 + 3 * a + c] = slabs[a][c];
        }
        break;
      }
      case ObjectShape::kEllipsoid: {
        k.shape = SM_SHAPE_ELLIPSOID;
        const std::array<Vec3, 3> w = object_inverse_axes(o);
        for (int c = 0; c < 3; ++c) {
          p[c] = o.center[c];
          for (int a = 0; a < 3; ++a) p[3 + 3 * a + c] = w[a][c];
        }
        break;
      }
      case ObjectShape::kCylinder: {
        if (o.frame == ObjectFrame::kLocal) {
          // An elliptic cylinder in the chart: W maps it to the circular one (walk_objects.h).
          k.shape = SM_SHAPE_LOCAL_CYLINDER;
          const std::array<Vec3, 3> w = object_inverse_axes(o);
          const Vec3 along = sub(o.to, o.from);
          for (int c = 0; c < 3; ++c) {
            p[c] = o.from[c];
            for (int a = 0; a < 3; ++a) p[3 + 3 * a + c] = w[a][c];
          }
          p[12] = dot(w[2], along);
          p[13] = o.radius;
          break;
        }
        k.shape = SM_SHAPE_CYLINDER;
        const Vec3 axis = sub(o.to, o.from);
        const double length = norm(axis);
        for (int c = 0; c < 3; ++c) {
          p[c] = o.from[c];
          p[3 + c] = axis[c] / length;
        }
        p[6] = length;
        p[7] = o.radius;
        break;
      }
      case ObjectShape::kDisc: {
        if (o.frame == ObjectFrame::kLocal) {
          k.shape = SM_SHAPE_LOCAL_DISC;
          const std::array<Vec3, 3> w = object_inverse_axes(o);
          for (int c = 0; c < 3; ++c) {
            p[c] = o.center[c];
            for (int a = 0; a < 3; ++a) p[3 + 3 * a + c] = w[a][c];
          }
          p[12] = o.radius;
          break;
        }
        k.shape = SM_SHAPE_DISC;
        const Vec3 n = normalized(o.normal);
        for (int c = 0; c < 3; ++c) {
          p[c] = o.center[c];
          p[3 + c] = n[c];
        }
        p[6] = o.radius;
        break;
      }
      case ObjectShape::kMesh:
        // Its hierarchy's records follow every object (below); padding is set there.
        k.shape = SM_SHAPE_MESH;
        break;
    }
    for (int n = 0; n < 16; ++n) k.p[n] = static_cast<R>(p[n]);
    k.padding = 0;
    out->objects.push_back(k);
  }
  // Mesh objects: their hierarchy nodes, then their triangles in leaf order, as records after the
  // objects (walk_objects.h), each pointer a record index.
  for (size_t id = 0; id < index.objects.size(); ++id) {
    const SceneObject& o = index.objects[id];
    if (o.shape != ObjectShape::kMesh) continue;
    if (id >= index.meshes.size() || index.meshes[id].nodes.empty())
      throw Error("objects: mesh object '" + o.name + "' has no triangle hierarchy");
    const MeshBvh& bvh = index.meshes[id];
    const size_t node_base = out->objects.size();
    const size_t triangle_base = node_base + bvh.nodes.size();
    if (triangle_base + bvh.faces.size() > static_cast<size_t>(INT32_MAX))
      throw Error("objects: mesh object '" + o.name + "' has too many triangles");
    out->objects[id].padding = static_cast<int32_t>(node_base);
    for (int c = 0; c < 3; ++c) {
      out->objects[id].p[c] = static_cast<R>(bvh.nodes[0].lo[c]);
      out->objects[id].p[3 + c] = static_cast<R>(bvh.nodes[0].hi[c]);
    }
    for (const MeshBvhNode& node : bvh.nodes) {
      typename K::sm_object k{};
      for (int c = 0; c < 3; ++c) {
        k.p[c] = static_cast<R>(node.lo[c]);
        k.p[3 + c] = static_cast<R>(node.hi[c]);
      }
      k.shape = node.count;
      k.padding = static_cast<int32_t>(node.count > 0 ? triangle_base + node.first
                                                      : node_base + node.first);
      out->objects.push_back(k);
    }
    for (int32_t f : bvh.faces) {
      typename K::sm_object k{};
      const auto& face = o.mesh_faces[static_cast<size_t>(f)];
      for (int v = 0; v < 3; ++v)
        for (int c = 0; c < 3; ++c) k.p[3 * v + c] = static_cast<R>(o.mesh_vertices[face[v]][c]);
      out->objects.push_back(k);
    }
  }
  out->tet_start = index.tet_start;
  out->tet_objects = index.tet_objects;
  out->tet_chart.resize(index.tet_chart.size());
  for (size_t t = 0; t < index.tet_chart.size(); ++t)
    for (int n = 0; n < 12; ++n) out->tet_chart[t].x[n] = static_cast<R>(index.tet_chart[t][n]);
  return out;
}

// The compact records (walk_compact.h) of a mesh, checked: every face link the records imply
// (one stored per face, the other two by cpair(next(s)) = prev(cpair(s))) must be the packed
// base's own, or the mesh cannot use the layout.
template <typename K>
std::vector<typename K::sm_tet_compact> kernel_compact(const PackedMesh& mesh) {
  std::vector<typename K::sm_tet_compact> tets =
      make_compact_tets<typename K::sm_tet_compact>(mesh.bases);
  for (size_t n = 0; n < mesh.bases.size(); ++n) {
    const int32_t implied = K::sm_compact_cpair(tets.data(), static_cast<int32_t>(n));
    if (implied != mesh.bases[n].cpair)
      throw Error("layout: the compact layout cannot hold this mesh: base " + std::to_string(n) +
                  " links to base " + std::to_string(mesh.bases[n].cpair) +
                  ", but its face's first link implies " + std::to_string(implied) +
                  "; use layout bases");
  }
  return tets;
}

// The walk kernel's bases in one precision (or, in the compact layout, its one record per tet
// instead), the face boundary ids, the smooth records (built only for a mesh walked in a smooth
// model): everything walk_ray reads.
template <typename K>
struct KernelMesh {
  std::vector<typename K::sm_base> bases;           // empty in the compact layout
  std::vector<typename K::sm_tet_compact> compact;  // one per tet in the compact layout, else empty
  std::vector<typename K::sm_tet_smooth> smooth;    // one per tet, or empty (flat walks only)
  // One per tet for the smooth-quadratic model (then `smooth` is empty), else empty.
  std::vector<typename K::sm_tet_smooth_quadratic> smooth_quadratic;
  // One per tet for the connection model, else empty.
  std::vector<typename K::sm_tet_connection> connection;
  std::vector<int32_t> face_boundary;
  int32_t base_count = 0;  // 12 per tet, whichever layout holds them
  WalkLayout layout = WalkLayout::kBases;
  // The scene's objects (Walker::set_objects); null: none, and the walk never looks for any.
  std::shared_ptr<const KernelObjects<K>> objects;
  explicit KernelMesh(const PackedMesh& mesh, GeodesicModel geodesics = GeodesicModel::kFlat,
                      WalkLayout walk_layout = WalkLayout::kBases)
      : bases(walk_layout == WalkLayout::kBases ? make_kernel_bases<typename K::sm_base>(mesh.bases)
                                                : std::vector<typename K::sm_base>{}),
        compact(walk_layout == WalkLayout::kCompact ? kernel_compact<K>(mesh)
                                                    : std::vector<typename K::sm_tet_compact>{}),
        smooth(geodesics == GeodesicModel::kFlat || geodesics == GeodesicModel::kSmoothQuadratic ||
                       geodesics == GeodesicModel::kConnection
                   ? std::vector<typename K::sm_tet_smooth>{}
                   : kernel_smooth<K>(mesh)),
        smooth_quadratic(geodesics == GeodesicModel::kSmoothQuadratic
                             ? kernel_smooth_quadratic<K>(mesh)
                             : std::vector<typename K::sm_tet_smooth_quadratic>{}),
        connection(geodesics == GeodesicModel::kConnection
                       ? kernel_connection<K>(mesh)
                       : std::vector<typename K::sm_tet_connection>{}),
        face_boundary(mesh.face_boundary),
        base_count(static_cast<int32_t>(mesh.bases.size())),
        layout(walk_layout) {
    require_layout_supports(walk_layout, geodesics);
  }
  bool has_smooth() const {
    return layout == WalkLayout::kBases &&
           smooth.size() * kBasesPerTet == static_cast<size_t>(base_count);
  }
  bool has_smooth_quadratic() const {
    return layout == WalkLayout::kBases &&
           smooth_quadratic.size() * kBasesPerTet == static_cast<size_t>(base_count);
  }
  bool has_connection() const {
    return layout == WalkLayout::kBases &&
           connection.size() * kBasesPerTet == static_cast<size_t>(base_count);
  }
  // Whether the records a walk in `model` reads are here; an Error naming the model if not.
  void require_records(GeodesicModel model) const {
    if (model == GeodesicModel::kConnection) {
      if (has_connection()) return;
      throw Error("geodesics: the kernel mesh has no connection records");
    }
    const bool quadratic = model == GeodesicModel::kSmoothQuadratic;
    if (model == GeodesicModel::kFlat || (quadratic ? has_smooth_quadratic() : has_smooth()))
      return;
    throw Error(std::string("geodesics: the kernel mesh has no smooth records for the ") +
                geodesic_model_name(model) + " model");
  }
};

struct WalkOptions {
  int32_t max_steps = 0;
  // A smooth model needs a KernelMesh built for one (its smooth records).
  GeodesicModel geodesics = GeodesicModel::kFlat;
};

// walk_ray's observer when nobody watches the steps (compiled out of the loop).
struct NoStepObserver {
  void operator()(const PathPoint&) const {}
};

// The host's walk loop, shared by the CPU walker, trace_path and the fidelity study, in every
// geodesic model; the OpenCL device runs the same rule (sm_walk_continues) in sm_walk_ray and
// sm_walk_ray_model. `on_step` sees the ray after every step that leaves it usable: each face
// crossing and, at a boundary, the exit point.
template <typename K, typename StepObserver = NoStepObserver>
RayHit walk_ray(const KernelMesh<K>& mesh, const RayStart& start, const WalkOptions& options,
                StepObserver&& on_step = {}) {
  const bool flat = options.geodesics == GeodesicModel::kFlat;
  const bool quadratic = options.geodesics == GeodesicModel::kSmoothQuadratic;
  const bool connection = options.geodesics == GeodesicModel::kConnection;
  mesh.require_records(options.geodesics);
  if (connection && mesh.objects)
    throw Error("geodesics: connection does not walk scenes with objects yet");
  const int32_t model = kernel_model(options.geodesics);
  // The records the model reads (the objects step takes both kinds; the other one is null).
  const typename K::sm_tet_smooth* smooth_records =
      flat || quadratic ? nullptr : mesh.smooth.data();
  const typename K::sm_tet_smooth_quadratic* quadratic_records =
      quadratic ? mesh.smooth_quadratic.data() : nullptr;
  typename K::sm_ray ray;
  K::sm_ray_init(&ray, to_kernel_start<K>(start), mesh.base_count);
  // One loop per model, so that the flat walk's loop is the kernel step alone (the model is
  // fixed for the whole walk; a test inside the loop cost the flat walk a few percent).
  auto observe = [&] {
    if constexpr (!std::is_same_v<std::decay_t<StepObserver>, NoStepObserver>) {
      if (ray.status != SM_STATUS_DEGENERATE)
        on_step(PathPoint{ray.base,
                          {static_cast<double>(ray.pos.u), static_cast<double>(ray.pos.v),
                           static_cast<double>(ray.pos.w)},
                          static_cast<double>(ray.length)});
    }
  };
  if (mesh.objects) {
    const KernelObjects<K>& o = *mesh.objects;
    while (K::sm_walk_continues(&ray, options.max_steps)) {
      K::sm_walk_step_objects(mesh.bases.data(), smooth_records, quadratic_records,
                              mesh.face_boundary.data(), o.objects.data(), o.tet_start.data(),
                              o.tet_objects.data(), o.tet_chart.data(), &ray, model);
      observe();
    }
  } else if (flat && mesh.layout == WalkLayout::kCompact) {
    while (K::sm_walk_continues(&ray, options.max_steps)) {
      K::sm_walk_step_compact(mesh.compact.data(), mesh.face_boundary.data(), &ray);
      observe();
    }
  } else if (flat) {
    while (K::sm_walk_continues(&ray, options.max_steps)) {
      K::sm_walk_step(mesh.bases.data(), mesh.face_boundary.data(), &ray);
      observe();
    }
  } else if (connection) {
    while (K::sm_walk_continues(&ray, options.max_steps)) {
      K::sm_walk_step_connection(mesh.bases.data(), mesh.connection.data(),
                                 mesh.face_boundary.data(), &ray);
      observe();
    }
  } else if (quadratic) {
    while (K::sm_walk_continues(&ray, options.max_steps)) {
      K::sm_walk_step_smooth_quadratic(mesh.bases.data(), mesh.smooth_quadratic.data(),
                                       mesh.face_boundary.data(), &ray);
      observe();
    }
  } else {
    while (K::sm_walk_continues(&ray, options.max_steps)) {
      K::sm_walk_step_smooth(mesh.bases.data(), mesh.smooth.data(), mesh.face_boundary.data(), &ray,
                             model);
      observe();
    }
  }
  return from_kernel_hit(K::sm_ray_result(&ray));
}

// Several rays in flight on one thread: up to `lanes` rays walk in turn, one step each, and a
// lane whose ray has ended takes the next ray. Each ray's arithmetic is walk_ray's, in the same
// order, so the hits are identical; what changes is that one ray's load of its next base
// overlaps another ray's arithmetic (the walk is a chain of dependent loads per ray).
// Writes hits[first..last) for rays[first..last).
template <typename K>
void walk_rays_in_flight(const KernelMesh<K>& mesh, const RayStart* rays, size_t first, size_t last,
                         const WalkOptions& options, int lanes, RayHit* hits) {
  constexpr int kMaxLanes = 16;
  const int lane_count = std::max(1, std::min(lanes, kMaxLanes));
  if (lane_count == 1) {
    for (size_t n = first; n < last; ++n) hits[n] = walk_ray(mesh, rays[n], options);
    return;
  }
  const bool flat = options.geodesics == GeodesicModel::kFlat;
  const bool quadratic = options.geodesics == GeodesicModel::kSmoothQuadratic;
  const bool connection = options.geodesics == GeodesicModel::kConnection;
  mesh.require_records(options.geodesics);
  if (connection && mesh.objects)
    throw Error("geodesics: connection does not walk scenes with objects yet");
  const int32_t model = kernel_model(options.geodesics);
  // The records the model reads (the objects step takes both kinds; the other one is null).
  const typename K::sm_tet_smooth* smooth_records =
      flat || quadratic ? nullptr : mesh.smooth.data();
  const typename K::sm_tet_smooth_quadratic* quadratic_records =
      quadratic ? mesh.smooth_quadratic.data() : nullptr;
  const int32_t base_count = mesh.base_count;
  const bool compact = mesh.layout == WalkLayout::kCompact;
  typename K::sm_ray lane_ray[kMaxLanes];
  size_t lane_index[kMaxLanes];
  bool lane_busy[kMaxLanes] = {};
  size_t next = first;
  int busy = 0;
  // Starts rays in a lane until one is still running (rays can end at their start: a degenerate
  // start, or max_steps 0).
  auto refill = [&](int l) {
    while (next < last) {
      const size_t n = next++;
      K::sm_ray_init(&lane_ray[l], to_kernel_start<K>(rays[n]), base_count);
      if (K::sm_walk_continues(&lane_ray[l], options.max_steps)) {
        lane_index[l] = n;
        lane_busy[l] = true;
        ++busy;
        return;
      }
      // A ray that ends where it starts (a bad base, max_steps 0) takes walk_ray's own result,
      // so that it is bit for bit the one-lane hit: in the float build, the hit of such a ray
      // read back from the lane array kept the start's double digits (observed with GCC 12 at
      // -O2), where walk_ray's returns them rounded to float.
      hits[n] = walk_ray(mesh, rays[n], options);
    }
  };
  for (int l = 0; l < lane_count; ++l) refill(l);
  while (busy > 0) {
    for (int l = 0; l < lane_count; ++l) {
      if (!lane_busy[l]) continue;
      typename K::sm_ray* ray = &lane_ray[l];
      if (const KernelObjects<K>* o = mesh.objects.get())
        K::sm_walk_step_objects(mesh.bases.data(), smooth_records, quadratic_records,
                                mesh.face_boundary.data(), o->objects.data(), o->tet_start.data(),
                                o->tet_objects.data(), o->tet_chart.data(), ray, model);
      else if (flat && compact)
        K::sm_walk_step_compact(mesh.compact.data(), mesh.face_boundary.data(), ray);
      else if (flat)
        K::sm_walk_step(mesh.bases.data(), mesh.face_boundary.data(), ray);
      else if (connection)
        K::sm_walk_step_connection(mesh.bases.data(), mesh.connection.data(),
                                   mesh.face_boundary.data(), ray);
      else if (quadratic)
        K::sm_walk_step_smooth_quadratic(mesh.bases.data(), mesh.smooth_quadratic.data(),
                                         mesh.face_boundary.data(), ray);
      else
        K::sm_walk_step_smooth(mesh.bases.data(), mesh.smooth.data(), mesh.face_boundary.data(),
                               ray, model);
      if (!K::sm_walk_continues(ray, options.max_steps)) {
        hits[lane_index[l]] = from_kernel_hit(K::sm_ray_result(ray));
        lane_busy[l] = false;
        --busy;
        refill(l);
      }
    }
  }
}

// The embedded OpenCL source (generated at build time from tracer/kernels/walk.cl).
const std::string& embedded_walk_kernel_source();

}  // namespace spacemesh
