/* A compact layout for the flat walk (issue 17): one record per tet instead of twelve sm_base
 * records, the frames derived on the fly. Included after walk.h and walk_smooth.h (for
 * sm_slot_vertices and sm_dot3), in the same C subset and with the same SM_REAL; no include
 * guard for the same reason. The CPU walker runs it with layout compact (walker.h's WalkLayout,
 * spacetrace's --layout compact, flat geodesics only); tests/tracer/compact_walk_test.cpp checks
 * it against the record layout.
 *
 * The record holds slot 0's frame (d, g, h, i, j, k), which places the tet's four local vertices
 * in one Cartesian frame: slot 0's (a, b, c, e) are local vertices (1, 2, 3, 0), so vertex 1 is
 * at 0, vertex 2 at (d, 0, 0), vertex 3 at (g, h, 0) and vertex 0 at (i, j, k). Any other slot's
 * frame is the same tet seen from its own edge: its x axis along b - a, its y axis in the face
 * plane towards c, z = x cross y (the twelve slots are the even permutations of the vertices, so
 * every frame has the apex at positive z). So that a frame costs no square root or division on
 * the ray's dependent chain, the record also holds the reciprocal edge lengths, and per face the
 * reciprocals of twice its area (1/h = d / (2 area)) and of the apex height over it (which the
 * passage divides by). The face neighbour is stored once per face, as the cpair of the face's
 * first slot 3f; the other two follow from cpair(next(s)) = prev(cpair(s)), since the neighbour
 * walks the shared triangle the other way round. */

typedef struct {
  SM_REAL frame0[6];       /* d, g, h, i, j, k of slot 0 */
  SM_REAL inv_edge[6];     /* 1 / length of edge sm_edge_index[4 a + b] */
  SM_REAL inv_two_area[4]; /* face f (slots 3f..3f+2): 1 / (2 area) = 1 / (d h) */
  SM_REAL inv_height[4];   /* face f: 1 / k, the apex's height over it */
  SM_INT cpair0[4];        /* cpair of slot 3 f for face f, or -1 on the boundary */
} sm_tet_compact;

/* The edge index of local vertices (a, b), either order. */
SM_CONSTANT SM_INT sm_edge_index[16] = {-1, 0, 1, 2, 0, -1, 3, 4, 1, 3, -1, 5, 2, 4, 5, -1};

/* Local vertex v of the tet in slot 0's Cartesian frame. */
SM_FUNC sm_vec3 sm_compact_vertex(const SM_GLOBAL sm_tet_compact* t, SM_INT v) {
  if (v == 1) return sm_vec((SM_REAL)0, (SM_REAL)0, (SM_REAL)0);
  if (v == 2) return sm_vec(t->frame0[0], (SM_REAL)0, (SM_REAL)0);
  if (v == 3) return sm_vec(t->frame0[1], t->frame0[2], (SM_REAL)0);
  return sm_vec(t->frame0[3], t->frame0[4], t->frame0[5]);
}

SM_FUNC sm_vec3 sm_sub3(sm_vec3 x, sm_vec3 y) {
  return sm_vec(x.u - y.u, x.v - y.v, x.w - y.w);
}

/* The frame of slot `slot` (d, g, h, i, j, k, inv_d, inv_h; k_ratio and cpair are left 0):
 * products and sums only. */
SM_FUNC sm_base sm_compact_frame(const SM_GLOBAL sm_tet_compact* t, SM_INT slot) {
  const SM_INT va = sm_slot_vertices[4 * slot + 0];
  const SM_INT vb = sm_slot_vertices[4 * slot + 1];
  const sm_vec3 a = sm_compact_vertex(t, va);
  const sm_vec3 ab = sm_sub3(sm_compact_vertex(t, vb), a);
  const sm_vec3 ac = sm_sub3(sm_compact_vertex(t, sm_slot_vertices[4 * slot + 2]), a);
  const sm_vec3 ae = sm_sub3(sm_compact_vertex(t, sm_slot_vertices[4 * slot + 3]), a);
  sm_base f;
  f.inv_d = t->inv_edge[sm_edge_index[4 * va + vb]];
  const sm_vec3 x = sm_vec(ab.u * f.inv_d, ab.v * f.inv_d, ab.w * f.inv_d);
  f.d = sm_dot3(ab, x);
  f.g = sm_dot3(ac, x);
  const sm_vec3 yv = sm_vec(ac.u - f.g * x.u, ac.v - f.g * x.v, ac.w - f.g * x.w);
  f.inv_h = f.d * t->inv_two_area[slot / 3];
  const sm_vec3 y = sm_vec(yv.u * f.inv_h, yv.v * f.inv_h, yv.w * f.inv_h);
  f.h = sm_dot3(yv, y);
  const sm_vec3 z = sm_vec(x.v * y.w - x.w * y.v, x.w * y.u - x.u * y.w, x.u * y.v - x.v * y.u);
  f.i = sm_dot3(ae, x);
  f.j = sm_dot3(ae, y);
  f.k = sm_dot3(ae, z);
  f.k_ratio = (SM_REAL)0;
  f.cpair = -1;
  return f;
}

/* cpair of base `base` (12 tet + slot) from the per-face links. */
SM_FUNC SM_INT sm_compact_cpair(const SM_GLOBAL sm_tet_compact* tets, SM_INT base) {
  const SM_INT slot = base % 12;
  const SM_INT first = tets[base / 12].cpair0[slot / 3];
  if (first < 0) return -1;
  const SM_INT turn = slot % 3;
  return turn == 0 ? first : turn == 1 ? sm_prev(first) : sm_next(first);
}

/* walk.h's sm_walk_step on the compact records, with its layout-free parts (walk.h's sm_step_*):
 * the same selection, length bound and frame turns; the length from the direction's Cartesian
 * norm in slot 0's frame (the same vector in any frame of the tet), and the passage from the two
 * derived frames. */
SM_FUNC void sm_walk_step_compact(const SM_GLOBAL sm_tet_compact* tets,
                                  const SM_GLOBAL SM_INT* face_boundary, sm_ray* ray) {
  SM_REAL t;
  const SM_INT exit_face = sm_step_select(ray, &t);
  if (exit_face < 0) return;
  SM_CHECK_INDEX(ray->base, ray->base_count, "base");
  const SM_INT slot = ray->base % 12;
  const SM_GLOBAL sm_tet_compact* tet = &tets[ray->base / 12];
  {
    const sm_vec3 a = sm_compact_vertex(tet, sm_slot_vertices[4 * slot + 0]);
    const sm_vec3 ab = sm_sub3(sm_compact_vertex(tet, sm_slot_vertices[4 * slot + 1]), a);
    const sm_vec3 ac = sm_sub3(sm_compact_vertex(tet, sm_slot_vertices[4 * slot + 2]), a);
    const sm_vec3 ae = sm_sub3(sm_compact_vertex(tet, sm_slot_vertices[4 * slot + 3]), a);
    const sm_vec3 dr = ray->dir;
    const sm_vec3 c =
        sm_vec(dr.u * ab.u + dr.v * ac.u + dr.w * ae.u, dr.u * ab.v + dr.v * ac.v + dr.w * ae.v,
               dr.u * ab.w + dr.v * ac.w + dr.w * ae.w);
    const SM_REAL speed = SM_SQRT(sm_dot3(c, c));
    if (ray->max_length > (SM_REAL)0 && sm_stop_at_length_speed(ray, t, speed)) return;
    ray->length += t * speed;
  }
  sm_vec3 p, d;
  const SM_INT h = sm_step_to_exit(ray, exit_face, t, &p, &d);
  const SM_INT next_base = sm_compact_cpair(tets, h);
  if (next_base < 0) {
    sm_step_boundary(face_boundary, ray, h, p, d);
    return;
  }
  SM_CHECK_INDEX(next_base, ray->base_count, "cpair");
  const sm_base crossed = sm_compact_frame(tet, h % 12);
  const sm_base cpair = sm_compact_frame(&tets[next_base / 12], next_base % 12);
  const sm_vec3 c = sm_vec(crossed.d * d.u + crossed.g * d.v + crossed.i * d.w,
                           crossed.h * d.v + crossed.j * d.w, crossed.k * d.w);
  /* -z / k' (walk.h's -k_ratio d.w), with 1/k' stored per face. */
  const SM_REAL w = -c.w * tets[next_base / 12].inv_height[(next_base % 12) / 3];
  const SM_REAL v = (c.v - cpair.j * w) * cpair.inv_h;
  const SM_REAL u = (-c.u - cpair.g * v - cpair.i * w) * cpair.inv_d;
  sm_step_enter(ray, next_base, p, sm_vec(u, v, w));
}

/* The whole flat walk of one ray on the compact records (base_count = 12 tets). */
SM_FUNC sm_ray_hit sm_walk_ray_compact(const SM_GLOBAL sm_tet_compact* tets,
                                       const SM_GLOBAL SM_INT* face_boundary, SM_INT base_count,
                                       sm_ray_start start, SM_INT max_steps) {
  sm_ray ray;
  sm_ray_init(&ray, start, base_count);
  while (sm_walk_continues(&ray, max_steps)) sm_walk_step_compact(tets, face_boundary, &ray);
  return sm_ray_result(&ray);
}
