/* Objects inside the space: the walk of walk.h, walk_smooth.h and walk_smooth_quadratic.h,
 * stopped at the first object surface the ray meets (docs/scenes.md). Included after those three,
 * in the same C subset and with the same SM_REAL; no include guard for the same reason.
 *
 * Inside one tet every geodesic model moves the ray along p + t d with a constant barycentric d
 * (the smooth models, linear or quadratic, turn d only at the exit), and the chart map is affine
 * per tet, so the ray's
 * piece in the tet is a straight chart segment P0 + t V, t in [0, t_exit]. That segment is
 * intersected exactly with every candidate object of the tet (the host bins them: a CSR list
 * from tet to object ids), and the smallest t wins. Tets without candidates go straight to the
 * model's own step, and a scene without objects never runs this code (its own entry points). */

/* Shapes and the meaning of sm_object.p for each (all chart coordinates):
 * sphere   p[0..2] centre, p[3] radius
 * box      p[0..2] centre, p[3..5] half sizes, p[6..14] its three slab normals n_a (the box is
 *          |n_a . (p - centre)| <= half size a): a chart box's unit axes (rows of a rotation),
 *          a local box's rows of the inverse of its chart edge frame (a parallelepiped)
 * cylinder p[0..2] the centre of one flat end, p[3..5] the unit axis towards the other,
 *          p[6] the length, p[7] the radius (capped)
 * disc     p[0..2] centre, p[3..5] unit normal, p[6] radius
 * mesh     p[0..5] the chart box of its triangles (lo, hi); `padding` is the record index of
 *          the root of its triangle hierarchy.
 * ellipsoid p[0..2] centre, p[3..11] the rows of W, which maps it to the unit ball
 *          (u = W (p - centre), surface |u| = 1): a local sphere placed in the chart.
 * local cylinder p[0..2] the chart centre of one flat end, p[3..11] the rows of W, which maps
 *          a chart offset from it to the tet's metric frame turned so the axis is the third
 *          coordinate (u = W (p - end)), p[12] the metric length, p[13] the metric radius
 * local disc p[0..2] chart centre, p[3..11] W as above (the normal is the third coordinate),
 *          p[12] the metric radius
 *
 * A mesh's hierarchy and triangles are records of the same buffer, after every object (so object
 * ids stay the scene's order and the kernel's arguments are those of the analytic shapes):
 * node     p[0..5] the chart box of its triangles (lo, hi); `shape` is the number of triangles
 *          of a leaf, 0 for an inner node; `padding` is the record of a leaf's first triangle
 *          (its triangles are consecutive records), or an inner node's second child (the first
 *          is the next record)
 * triangle p[0..8] its three vertices */
#define SM_SHAPE_SPHERE 0
#define SM_SHAPE_BOX 1
#define SM_SHAPE_CYLINDER 2
#define SM_SHAPE_DISC 3
#define SM_SHAPE_MESH 4
#define SM_SHAPE_ELLIPSOID 5
#define SM_SHAPE_LOCAL_CYLINDER 6
#define SM_SHAPE_LOCAL_DISC 7
/* Deep enough for any median-split hierarchy the host builds (depth <= log2 of the triangles). */
#define SM_MESH_STACK 64

typedef struct {
  SM_REAL p[16];
  SM_INT shape;
  SM_INT padding; /* keeps the layout identical on host and device */
} sm_object;

/* The four chart vertices of a tet, in its local vertex order (x0 y0 z0 x1 ...). */
typedef struct {
  SM_REAL x[12];
} sm_tet_chart;

SM_FUNC sm_vec3 sm_chart_vertex(const SM_GLOBAL sm_tet_chart* c, SM_INT v) {
  return sm_vec(c->x[3 * v], c->x[3 * v + 1], c->x[3 * v + 2]);
}

/* The smaller of the crossings t0, t1 of a surface that lie in [0, t_max], or SM_INFINITY. */
SM_FUNC SM_REAL sm_first_in(SM_REAL t0, SM_REAL t1, SM_REAL t_max) {
  SM_REAL best = SM_INFINITY;
  if (t0 >= (SM_REAL)0 && t0 <= t_max) best = t0;
  if (t1 >= (SM_REAL)0 && t1 <= t_max && t1 < best) best = t1;
  return best;
}

/* The real roots t0 <= t1 of a t^2 + 2 b t + c = 0 (a > 0); returns 0 when there are none. The
 * stable form q = -(b + sign(b) sqrt(b^2 - a c)), t = q / a and c / q, avoids cancellation. */
SM_FUNC SM_INT sm_quadratic(SM_REAL a, SM_REAL b, SM_REAL c, SM_REAL* t0, SM_REAL* t1) {
  if (!(a > (SM_REAL)0)) return 0;
  const SM_REAL disc = b * b - a * c;
  if (disc < (SM_REAL)0) return 0;
  const SM_REAL s = SM_SQRT(disc);
  const SM_REAL q = b >= (SM_REAL)0 ? -(b + s) : -(b - s);
  if (q == (SM_REAL)0) {
    *t0 = (SM_REAL)0;
    *t1 = (SM_REAL)0;
    return 1;
  }
  const SM_REAL r0 = q / a, r1 = c / q;
  *t0 = r0 < r1 ? r0 : r1;
  *t1 = r0 < r1 ? r1 : r0;
  return 1;
}

/* The first crossing in [0, t_max] of oc + t V (oc relative to the centre of one flat end) with
 * the capped cylinder along the unit axis, of the given length and radius, or SM_INFINITY. */
SM_FUNC SM_REAL sm_cylinder_hit(sm_vec3 oc, sm_vec3 V, sm_vec3 axis, SM_REAL length, SM_REAL radius,
                                SM_REAL t_max) {
  const SM_REAL qa = sm_dot3(oc, axis), va = sm_dot3(V, axis);
  const sm_vec3 qp = sm_vec(oc.u - qa * axis.u, oc.v - qa * axis.v, oc.w - qa * axis.w);
  const sm_vec3 vp = sm_vec(V.u - va * axis.u, V.v - va * axis.v, V.w - va * axis.w);
  SM_REAL best = SM_INFINITY;
  SM_REAL t0, t1;
  /* The side, where the axial coordinate lies between the ends. */
  if (sm_quadratic(sm_dot3(vp, vp), sm_dot3(qp, vp), sm_dot3(qp, qp) - radius * radius, &t0, &t1)) {
    const SM_REAL s0 = qa + t0 * va, s1 = qa + t1 * va;
    if (s0 >= (SM_REAL)0 && s0 <= length) best = sm_first_in(t0, best, t_max);
    if (s1 >= (SM_REAL)0 && s1 <= length) best = sm_first_in(t1, best, t_max);
  }
  /* The two flat ends, inside the radius. */
  if (va != (SM_REAL)0) {
    for (SM_INT e = 0; e < 2; ++e) {
      const SM_REAL t = ((e ? length : (SM_REAL)0) - qa) / va;
      const sm_vec3 r = sm_vec(qp.u + t * vp.u, qp.v + t * vp.v, qp.w + t * vp.w);
      if (sm_dot3(r, r) <= radius * radius) best = sm_first_in(t, best, t_max);
    }
  }
  return best;
}

/* The crossing in [0, t_max] of oc + t V (oc relative to the centre) with the disc of unit
 * normal n and the given radius, or SM_INFINITY. */
SM_FUNC SM_REAL sm_disc_hit(sm_vec3 oc, sm_vec3 V, sm_vec3 n, SM_REAL radius, SM_REAL t_max) {
  const SM_REAL rate = sm_dot3(n, V);
  if (rate == (SM_REAL)0) return SM_INFINITY;
  const SM_REAL t = -sm_dot3(n, oc) / rate;
  const sm_vec3 r = sm_vec(oc.u + t * V.u, oc.v + t * V.v, oc.w + t * V.w);
  if (sm_dot3(r, r) > radius * radius) return SM_INFINITY;
  return sm_first_in(t, SM_INFINITY, t_max);
}

/* The first crossing of the chart segment P0 + t V (t in [0, t_max]) with the object's surface,
 * or SM_INFINITY. A segment that starts inside a solid object meets its surface from within
 * (a camera inside a ball sees the ball's inside). */
SM_FUNC SM_REAL sm_intersect_object(const SM_GLOBAL sm_object* o, sm_vec3 P0, sm_vec3 V,
                                    SM_REAL t_max) {
  const SM_GLOBAL SM_REAL* p = o->p;
  if (o->shape == SM_SHAPE_SPHERE) {
    const sm_vec3 oc = sm_vec(P0.u - p[0], P0.v - p[1], P0.w - p[2]);
    SM_REAL t0, t1;
    if (!sm_quadratic(sm_dot3(V, V), sm_dot3(oc, V), sm_dot3(oc, oc) - p[3] * p[3], &t0, &t1))
      return SM_INFINITY;
    return sm_first_in(t0, t1, t_max);
  }
  if (o->shape == SM_SHAPE_ELLIPSOID) {
    /* The unit sphere in u = W (p - c): the segment is u0 + t U there, with the same t. */
    const sm_vec3 oc = sm_vec(P0.u - p[0], P0.v - p[1], P0.w - p[2]);
    const sm_vec3 r0 = sm_vec(p[3], p[4], p[5]), r1 = sm_vec(p[6], p[7], p[8]),
                  r2 = sm_vec(p[9], p[10], p[11]);
    const sm_vec3 u0 = sm_vec(sm_dot3(r0, oc), sm_dot3(r1, oc), sm_dot3(r2, oc));
    const sm_vec3 U = sm_vec(sm_dot3(r0, V), sm_dot3(r1, V), sm_dot3(r2, V));
    SM_REAL t0, t1;
    if (!sm_quadratic(sm_dot3(U, U), sm_dot3(u0, U), sm_dot3(u0, u0) - (SM_REAL)1, &t0, &t1))
      return SM_INFINITY;
    return sm_first_in(t0, t1, t_max);
  }
  if (o->shape == SM_SHAPE_BOX) {
    /* Slabs in the box's own axes: the segment is inside for t in [t_near, t_far]. */
    const sm_vec3 oc = sm_vec(P0.u - p[0], P0.v - p[1], P0.w - p[2]);
    SM_REAL t_near = -SM_INFINITY, t_far = SM_INFINITY;
    for (SM_INT a = 0; a < 3; ++a) {
      const sm_vec3 axis = sm_vec(p[6 + 3 * a], p[7 + 3 * a], p[8 + 3 * a]);
      const SM_REAL q = sm_dot3(axis, oc), r = sm_dot3(axis, V), h = p[3 + a];
      if (r == (SM_REAL)0) {
        if (q < -h || q > h) return SM_INFINITY;
        continue;
      }
      SM_REAL s0 = (-h - q) / r, s1 = (h - q) / r;
      if (s0 > s1) {
        const SM_REAL swap = s0;
        s0 = s1;
        s1 = swap;
      }
      if (s0 > t_near) t_near = s0;
      if (s1 < t_far) t_far = s1;
    }
    if (!(t_near <= t_far)) return SM_INFINITY;
    return sm_first_in(t_near, t_far, t_max);
  }
  if (o->shape == SM_SHAPE_CYLINDER) {
    const sm_vec3 oc = sm_vec(P0.u - p[0], P0.v - p[1], P0.w - p[2]);
    return sm_cylinder_hit(oc, V, sm_vec(p[3], p[4], p[5]), p[6], p[7], t_max);
  }
  if (o->shape == SM_SHAPE_DISC) {
    const sm_vec3 oc = sm_vec(P0.u - p[0], P0.v - p[1], P0.w - p[2]);
    return sm_disc_hit(oc, V, sm_vec(p[3], p[4], p[5]), p[6], t_max);
  }
  if (o->shape == SM_SHAPE_LOCAL_CYLINDER || o->shape == SM_SHAPE_LOCAL_DISC) {
    /* In u = W (p - p0) the object is the circular one along the third axis; the segment is
     * u0 + t U there, with the same t. */
    const sm_vec3 oc = sm_vec(P0.u - p[0], P0.v - p[1], P0.w - p[2]);
    const sm_vec3 r0 = sm_vec(p[3], p[4], p[5]), r1 = sm_vec(p[6], p[7], p[8]),
                  r2 = sm_vec(p[9], p[10], p[11]);
    const sm_vec3 u0 = sm_vec(sm_dot3(r0, oc), sm_dot3(r1, oc), sm_dot3(r2, oc));
    const sm_vec3 U = sm_vec(sm_dot3(r0, V), sm_dot3(r1, V), sm_dot3(r2, V));
    const sm_vec3 along = sm_vec((SM_REAL)0, (SM_REAL)0, (SM_REAL)1);
    if (o->shape == SM_SHAPE_LOCAL_CYLINDER)
      return sm_cylinder_hit(u0, U, along, p[12], p[13], t_max);
    return sm_disc_hit(u0, U, along, p[12], t_max);
  }
  return SM_INFINITY;
}

/* Whether the chart segment P0 + t V, t in [0, t_max], meets the box p[0..5] (slabs). */
SM_FUNC SM_INT sm_segment_meets_box(const SM_GLOBAL SM_REAL* p, sm_vec3 P0, sm_vec3 V,
                                    SM_REAL t_max) {
  SM_REAL t_near = (SM_REAL)0, t_far = t_max;
  const SM_REAL q[3] = {P0.u, P0.v, P0.w}, r[3] = {V.u, V.v, V.w};
  for (SM_INT a = 0; a < 3; ++a) {
    if (r[a] == (SM_REAL)0) {
      if (q[a] < p[a] || q[a] > p[3 + a]) return 0;
      continue;
    }
    SM_REAL s0 = (p[a] - q[a]) / r[a], s1 = (p[3 + a] - q[a]) / r[a];
    if (s0 > s1) {
      const SM_REAL swap = s0;
      s0 = s1;
      s1 = swap;
    }
    if (s0 > t_near) t_near = s0;
    if (s1 < t_far) t_far = s1;
    if (t_near > t_far) return 0;
  }
  return 1;
}

/* The crossing t in [0, t_max] of P0 + t V with the triangle p[0..8] (Moller-Trumbore, seen
 * from both sides), or SM_INFINITY. */
SM_FUNC SM_REAL sm_intersect_triangle(const SM_GLOBAL SM_REAL* p, sm_vec3 P0, sm_vec3 V,
                                      SM_REAL t_max) {
  const sm_vec3 e1 = sm_vec(p[3] - p[0], p[4] - p[1], p[5] - p[2]);
  const sm_vec3 e2 = sm_vec(p[6] - p[0], p[7] - p[1], p[8] - p[2]);
  const sm_vec3 pv =
      sm_vec(V.v * e2.w - V.w * e2.v, V.w * e2.u - V.u * e2.w, V.u * e2.v - V.v * e2.u);
  const SM_REAL det = sm_dot3(e1, pv);
  if (det == (SM_REAL)0) return SM_INFINITY;
  const SM_REAL inv = (SM_REAL)1 / det;
  const sm_vec3 s = sm_vec(P0.u - p[0], P0.v - p[1], P0.w - p[2]);
  const SM_REAL u = sm_dot3(s, pv) * inv;
  if (u < (SM_REAL)0 || u > (SM_REAL)1) return SM_INFINITY;
  const sm_vec3 qv =
      sm_vec(s.v * e1.w - s.w * e1.v, s.w * e1.u - s.u * e1.w, s.u * e1.v - s.v * e1.u);
  const SM_REAL v = sm_dot3(V, qv) * inv;
  if (v < (SM_REAL)0 || u + v > (SM_REAL)1) return SM_INFINITY;
  const SM_REAL t = sm_dot3(e2, qv) * inv;
  return sm_first_in(t, SM_INFINITY, t_max);
}

/* The first crossing of P0 + t V (t in [0, t_max]) with a mesh object's triangles: its
 * hierarchy walked with a stack, skipping every node whose box the segment misses up to the
 * nearest crossing found so far. */
SM_FUNC SM_REAL sm_intersect_mesh(const SM_GLOBAL sm_object* objects, const SM_GLOBAL sm_object* o,
                                  sm_vec3 P0, sm_vec3 V, SM_REAL t_max) {
  SM_REAL best = SM_INFINITY;
  SM_INT stack[SM_MESH_STACK];
  SM_INT top = 0;
  stack[top++] = o->padding;
  while (top > 0) {
    const SM_GLOBAL sm_object* node = &objects[stack[--top]];
    const SM_REAL reach = best < t_max ? best : t_max;
    if (!sm_segment_meets_box(node->p, P0, V, reach)) continue;
    if (node->shape > 0) {
      for (SM_INT k = 0; k < node->shape; ++k) {
        const SM_REAL t = sm_intersect_triangle(objects[node->padding + k].p, P0, V, reach);
        if (t < best) best = t;
      }
    } else if (top + 2 <= SM_MESH_STACK) {
      stack[top++] = node->padding;
      stack[top++] = (SM_INT)(node - objects) + 1;
    }
  }
  return best;
}

/* One step with objects: if the ray's tet holds candidate objects, its chart segment up to the
 * exit face is intersected with each, and the first hit ends the ray there with status object
 * (the object's index in `boundary`; the position is the hit point in the same base). Otherwise,
 * or when the segment meets none, the model's own step runs unchanged: sm_walk_step,
 * sm_walk_step_smooth (records `smooth`) or sm_walk_step_smooth_quadratic (records `quadratic`);
 * the records the model does not read may be null. */
SM_FUNC void sm_walk_step_objects(
    const SM_GLOBAL sm_base* bases, const SM_GLOBAL sm_tet_smooth* smooth,
    const SM_GLOBAL sm_tet_smooth_quadratic* quadratic, const SM_GLOBAL SM_INT* face_boundary,
    const SM_GLOBAL sm_object* objects, const SM_GLOBAL SM_INT* tet_start,
    const SM_GLOBAL SM_INT* tet_objects, const SM_GLOBAL sm_tet_chart* tet_chart, sm_ray* ray,
    SM_INT model) {
  SM_CHECK_INDEX(ray->base, ray->base_count, "base");
  const SM_INT tet = ray->base / 12;
  const SM_INT first = tet_start[tet], last = tet_start[tet + 1];
  if (first < last) {
    /* The segment the model's step moves the position along: in the smooth models' unturned
     * tets the chart direction of the ray's tangent, not its in-tet direction. */
    const SM_INT quadratic_model = model == SM_GEODESIC_SMOOTH_QUADRATIC;
    const SM_INT unturned =
        model != SM_GEODESIC_FLAT &&
        (quadratic_model ? quadratic[tet].normal[0] : smooth[tet].normal[0]) < (SM_REAL)0;
    const sm_vec3 d = !unturned         ? ray->dir
                      : quadratic_model ? sm_quadratic_motion(&quadratic[tet], ray)
                                        : sm_smooth_motion(&smooth[tet], ray);
    SM_REAL t_exit;
    const SM_INT exit_face = sm_select_exit(ray->pos, d, &t_exit);
    if (exit_face >= 0 && SM_ISFINITE(t_exit)) {
      /* The segment in the chart: the slot's vertices a, b, c, e carry weights
       * (1-u-v-w, u, v, w), so P = a + u (b-a) + v (c-a) + w (e-a). */
      const SM_INT slot = ray->base % 12;
      const SM_GLOBAL sm_tet_chart* c = &tet_chart[tet];
      const sm_vec3 xa = sm_chart_vertex(c, sm_slot_vertices[4 * slot + 0]);
      const sm_vec3 xb = sm_chart_vertex(c, sm_slot_vertices[4 * slot + 1]);
      const sm_vec3 xc = sm_chart_vertex(c, sm_slot_vertices[4 * slot + 2]);
      const sm_vec3 xe = sm_chart_vertex(c, sm_slot_vertices[4 * slot + 3]);
      const sm_vec3 eb = sm_vec(xb.u - xa.u, xb.v - xa.v, xb.w - xa.w);
      const sm_vec3 ec = sm_vec(xc.u - xa.u, xc.v - xa.v, xc.w - xa.w);
      const sm_vec3 ee = sm_vec(xe.u - xa.u, xe.v - xa.v, xe.w - xa.w);
      const sm_vec3 q = ray->pos;
      const sm_vec3 P0 = sm_vec(xa.u + q.u * eb.u + q.v * ec.u + q.w * ee.u,
                                xa.v + q.u * eb.v + q.v * ec.v + q.w * ee.v,
                                xa.w + q.u * eb.w + q.v * ec.w + q.w * ee.w);
      const sm_vec3 V =
          sm_vec(d.u * eb.u + d.v * ec.u + d.w * ee.u, d.u * eb.v + d.v * ec.v + d.w * ee.v,
                 d.u * eb.w + d.v * ec.w + d.w * ee.w);
      SM_REAL best = SM_INFINITY;
      SM_INT hit = -1;
      for (SM_INT k = first; k < last; ++k) {
        const SM_INT id = tet_objects[k];
        const SM_REAL t = objects[id].shape == SM_SHAPE_MESH
                              ? sm_intersect_mesh(objects, &objects[id], P0, V, t_exit)
                              : sm_intersect_object(&objects[id], P0, V, t_exit);
        if (t < best) {
          best = t;
          hit = id;
        }
      }
      /* An object beyond the length bound is not reached: the model's step below ends the ray
       * by length first, in this tet. */
      SM_REAL speed = sm_cartesian_norm(&bases[ray->base], ray->dir);
      if (unturned) speed = SM_SQRT(speed * speed + ray->out_of_plane * ray->out_of_plane);
      const SM_REAL object_length = ray->length + best * speed;
      if (hit >= 0 && ray->max_length > (SM_REAL)0 && object_length > ray->max_length) hit = -1;
      if (hit >= 0) {
        ray->steps += 1;
        ray->length = object_length;
        ray->pos = sm_vec(q.u + best * d.u, q.v + best * d.v, q.w + best * d.w);
        ray->boundary = hit;
        ray->status = SM_STATUS_OBJECT;
        return;
      }
    }
  }
  if (model == SM_GEODESIC_FLAT)
    sm_walk_step(bases, face_boundary, ray);
  else if (model == SM_GEODESIC_SMOOTH_QUADRATIC)
    sm_walk_step_smooth_quadratic(bases, quadratic, face_boundary, ray);
  else
    sm_walk_step_smooth(bases, smooth, face_boundary, ray, model);
}

/* The whole walk of one ray among objects, in a geodesic model (the records it does not read may
 * be null, as in sm_walk_step_objects). */
SM_FUNC sm_ray_hit sm_walk_ray_objects(
    const SM_GLOBAL sm_base* bases, const SM_GLOBAL sm_tet_smooth* smooth,
    const SM_GLOBAL sm_tet_smooth_quadratic* quadratic, const SM_GLOBAL SM_INT* face_boundary,
    SM_INT base_count, const SM_GLOBAL sm_object* objects, const SM_GLOBAL SM_INT* tet_start,
    const SM_GLOBAL SM_INT* tet_objects, const SM_GLOBAL sm_tet_chart* tet_chart,
    sm_ray_start start, SM_INT max_steps, SM_INT model) {
  sm_ray ray;
  sm_ray_init(&ray, start, base_count);
  while (sm_walk_continues(&ray, max_steps))
    sm_walk_step_objects(bases, smooth, quadratic, face_boundary, objects, tet_start, tet_objects,
                         tet_chart, &ray, model);
  return sm_ray_result(&ray);
}
