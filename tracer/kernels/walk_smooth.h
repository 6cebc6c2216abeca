/* The smooth geodesic model: the walk of walk.h, with the ray's direction turned at every tet by
 * the interpolated normals of the smooth hypersurface (docs/tracer.md, "Smooth geodesics").
 * Included after walk.h, in the same C subset and with the same SM_REAL; no include guard for
 * the same reason.
 *
 * Per tet the host stores the vertex normals in the tet's own terms, which every base frame of
 * the tet shares up to the slot permutation: for local vertex i, normal[i] is the component of
 * its unit normal n_i along the tet's facet normal N (the unit R^4 normal of the tet's 3-plane),
 * and tangent[4 j + i] the weight change at local vertex j of n_i's tangential part (so that
 * n_i = normal[i] N + sum_j tangent[4 j + i] p_j). Normals interpolate linearly across the tet,
 * so the interpolated normal at weights l is sum_i l_i normal[i] N plus the tangential weight
 * change sum_i l_i tangent[4 j + i] at each j.
 *
 * Per local face f: hinge_cos[f] = m . m' and hinge_sin[f] = (N . m') / k', where m is the unit
 * vector in this tet's 3-plane orthogonal to face f pointing out of the tet, m' the unit vector in
 * the neighbour's 3-plane orthogonal to the face pointing into the neighbour, and k' the height of
 * the neighbour's apex over the face (the division is done once on the host). A flat hinge has
 * hinge_cos = 1 and hinge_sin = 0. Boundary faces hold 1 and 0.
 *
 * normal[0] == 0 marks a tet that walks flat (a vertex without a smooth normal, or a normal more
 * than ~84 degrees from the facet normal). */

typedef struct {
  SM_REAL normal[4];
  SM_REAL tangent[16];
  SM_REAL hinge_cos[4];
  SM_REAL hinge_sin[4];
} sm_tet_smooth;

/* The geodesic models (the launch's `model` argument). SM_GEODESIC_SMOOTH lifts the in-tet
 * direction to the tangent 3-space of the interpolated normal before turning it (so that the
 * turn carries a smooth tangent vector); SM_GEODESIC_SMOOTH_UNLIFTED turns the in-tet direction
 * itself, the plain rotation-then-projection candidate, kept to measure against. */
#define SM_GEODESIC_FLAT 0
#define SM_GEODESIC_SMOOTH 1
#define SM_GEODESIC_SMOOTH_UNLIFTED 2

/* The local vertices (a, b, c, e) of each slot: walk.h's frames, as bases.cpp's base_vertices. */
SM_CONSTANT SM_INT sm_slot_vertices[48] = {1, 2, 3, 0, 2, 3, 1, 0, 3, 1, 2, 0, 0, 3, 2, 1,
                                           3, 2, 0, 1, 2, 0, 3, 1, 0, 1, 3, 2, 1, 3, 0, 2,
                                           3, 0, 1, 2, 0, 2, 1, 3, 2, 1, 0, 3, 1, 0, 2, 3};

/* The interpolated normal at barycentric position p of slot `slot`: its component along the
 * facet normal (returned) and its tangential part as a barycentric direction of the slot. */
SM_FUNC SM_REAL sm_interpolated_normal(const SM_GLOBAL sm_tet_smooth* s, SM_INT slot, sm_vec3 p,
                                       sm_vec3* tangent) {
  /* Read through the slot's vertex indices rather than scattering the weights into an indexed
   * private array, which a GPU compiler would have to keep in memory. */
  const SM_INT va = sm_slot_vertices[4 * slot + 0];
  const SM_INT vb = sm_slot_vertices[4 * slot + 1];
  const SM_INT vc = sm_slot_vertices[4 * slot + 2];
  const SM_INT ve = sm_slot_vertices[4 * slot + 3];
  const SM_REAL wa = (SM_REAL)1 - p.u - p.v - p.w;
  const SM_GLOBAL SM_REAL* t = s->tangent;
  *tangent = sm_vec(
      wa * t[4 * vb + va] + p.u * t[4 * vb + vb] + p.v * t[4 * vb + vc] + p.w * t[4 * vb + ve],
      wa * t[4 * vc + va] + p.u * t[4 * vc + vb] + p.v * t[4 * vc + vc] + p.w * t[4 * vc + ve],
      wa * t[4 * ve + va] + p.u * t[4 * ve + vb] + p.v * t[4 * ve + vc] + p.w * t[4 * ve + ve]);
  return wa * s->normal[va] + p.u * s->normal[vb] + p.v * s->normal[vc] + p.w * s->normal[ve];
}

SM_FUNC SM_REAL sm_dot3(sm_vec3 x, sm_vec3 y) {
  return x.u * y.u + x.v * y.v + x.w * y.w;
}

/* The turn inside one tet, from the entry position p0 to the exit position p1 (both in the frame
 * of `b`, slot `slot`): the minimal rotation carrying the unit normal a = n(p0) to b = n(p1),
 *   S' = S - ((a+b).S / (1 + a.b)) (a+b) + 2 (a.S) b,
 * applied to the direction S = D + sigma N (sigma chosen so that S . a = 0 when lifting, else 0).
 * Returns S' as its barycentric tangential part (the new direction before the passage) and its
 * component along the facet normal (*normal_part). */
SM_FUNC sm_vec3 sm_smooth_turn(const SM_GLOBAL sm_base* b, const SM_GLOBAL sm_tet_smooth* s,
                               SM_INT slot, sm_vec3 p0, sm_vec3 p1, sm_vec3 d, SM_INT model,
                               SM_REAL* normal_part) {
  sm_vec3 ta, tb;
  const SM_REAL alpha_a = sm_interpolated_normal(s, slot, p0, &ta);
  const SM_REAL alpha_b = sm_interpolated_normal(s, slot, p1, &tb);
  const sm_vec3 ca = sm_to_cartesian(b, ta);
  const sm_vec3 cb = sm_to_cartesian(b, tb);
  const sm_vec3 cd = sm_to_cartesian(b, d);
  const SM_REAL inv_a = (SM_REAL)1 / SM_SQRT(alpha_a * alpha_a + sm_dot3(ca, ca));
  const SM_REAL inv_b = (SM_REAL)1 / SM_SQRT(alpha_b * alpha_b + sm_dot3(cb, cb));
  const SM_REAL ta_d = sm_dot3(ca, cd);
  const SM_REAL sigma = model == SM_GEODESIC_SMOOTH ? -ta_d / alpha_a : (SM_REAL)0;
  const SM_REAL a_s = inv_a * (ta_d + sigma * alpha_a);
  const SM_REAL b_s = inv_b * (sm_dot3(cb, cd) + sigma * alpha_b);
  const SM_REAL a_b = inv_a * inv_b * (alpha_a * alpha_b + sm_dot3(ca, cb));
  const SM_REAL x = -(a_s + b_s) / ((SM_REAL)1 + a_b);
  const SM_REAL y = (SM_REAL)2 * a_s;
  const SM_REAL xa = x * inv_a;
  const SM_REAL xb = (x + y) * inv_b;
  *normal_part = sigma + xa * alpha_a + xb * alpha_b;
  return sm_vec(d.u + xa * ta.u + xb * tb.u, d.v + xa * ta.v + xb * tb.v,
                d.w + xa * ta.w + xb * tb.w);
}

/* One step of the smooth model: walk.h's sm_walk_step, with the direction turned from the entry
 * to the exit normal and, at the passage, projected onto the neighbour's 3-plane through the
 * hinge. A tet marked flat takes walk.h's step unchanged. */
SM_FUNC void sm_walk_step_smooth(const SM_GLOBAL sm_base* bases,
                                 const SM_GLOBAL sm_tet_smooth* smooth,
                                 const SM_GLOBAL SM_INT* face_boundary, sm_ray* ray, SM_INT model) {
  SM_CHECK_INDEX(ray->base, ray->base_count, "base");
  const SM_INT slot = ray->base % 12;
  const SM_INT tet = ray->base / 12;
  const SM_GLOBAL sm_tet_smooth* s = &smooth[tet];
  if (!(s->normal[0] > (SM_REAL)0)) {
    sm_walk_step(bases, face_boundary, ray);
    return;
  }
  ray->steps += 1;
  SM_REAL t;
  const SM_INT exit_face = sm_select_exit(ray->pos, ray->dir, &t);
  if (exit_face < 0 || !SM_ISFINITE(t)) {
    ray->status = SM_STATUS_DEGENERATE;
    return;
  }
  const SM_GLOBAL sm_base* b = &bases[ray->base];
  if (sm_stop_at_length(b, ray, t)) return;
  ray->length += t * sm_cartesian_norm(b, ray->dir);
  sm_vec3 p =
      sm_vec(ray->pos.u + t * ray->dir.u, ray->pos.v + t * ray->dir.v, ray->pos.w + t * ray->dir.w);
  SM_REAL normal_part;
  sm_vec3 d = sm_smooth_turn(b, s, slot, ray->pos, p, ray->dir, model, &normal_part);
  if (exit_face == SM_EXIT_PREV_PAIR) {
    p = sm_position_to_prev(p);
    d = sm_direction_to_prev(d);
  } else if (exit_face == SM_EXIT_NEXT_PAIR) {
    p = sm_position_to_next(p);
    d = sm_direction_to_next(d);
  }
  if (exit_face != SM_EXIT_BASE) {
    p = sm_position_to_pair(p);
    d = sm_direction_to_pair(d);
  }
  const SM_INT h = ray->base - slot + sm_exit_slot[4 * slot + exit_face];
  p = sm_clamp_to_face(p);
  if (!(d.w < (SM_REAL)0)) {
    /* The turn carried a ray that met the face almost tangentially back into this tet (in the
     * frame of h, whose base face is the exit face, leaving means d.w < 0): the smooth geodesic
     * grazes the face here without crossing it. It goes on inside this tet, from the face, and
     * the next step picks another exit (a ray stopped here instead was lost as degenerate). */
    ray->pos = p;
    ray->dir = d;
    ray->base = h;
    return;
  }
  const SM_INT next_base = bases[h].cpair;
  if (next_base < 0) {
    SM_CHECK_INDEX(h / 3, ray->base_count / 3, "face_boundary index");
    ray->pos = p;
    ray->dir = d;
    ray->base = h;
    ray->boundary = face_boundary[h / 3];
    ray->status = SM_STATUS_BOUNDARY;
    return;
  }
  SM_CHECK_INDEX(next_base, ray->base_count, "cpair");
  /* The passage of walk.h with the height over the face replaced by the projection onto the
   * neighbour's 3-plane: the out-of-face part -z and the normal part combine through the hinge
   * into the neighbour's height, z' = (-z cos + normal_part sin) (one division folded into
   * hinge_sin on the host, and k / k' into the kernel base's k_ratio). */
  const SM_GLOBAL sm_base* crossed = &bases[h];
  const SM_GLOBAL sm_base* cpair = &bases[next_base];
  const SM_INT face = (h % 12) / 3;
  const sm_vec3 c = sm_to_cartesian(crossed, d);
  const SM_REAL w = -crossed->k_ratio * s->hinge_cos[face] * d.w + normal_part * s->hinge_sin[face];
  const SM_REAL v = (c.v - cpair->j * w) * cpair->inv_h;
  const SM_REAL u = (-c.u - cpair->g * v - cpair->i * w) * cpair->inv_d;
  /* A ray that meets the face almost tangentially can be turned back across it by the
   * projection (its normal part outweighs its tiny out-of-face part). The face is then crossed
   * as the flat walk crosses it, unfolded, which keeps the ray going. */
  d = w > (SM_REAL)0 ? sm_vec(u, v, w) : sm_direction_passage(crossed, cpair, d);
  ray->pos = sm_position_passage(p);
  ray->dir = d;
  ray->base = next_base;
  ray->crossings += 1;
  if (!(d.w > (SM_REAL)0) || !SM_ISFINITE(d.u) || !SM_ISFINITE(d.v))
    ray->status = SM_STATUS_DEGENERATE;
}

/* The whole walk of one ray in a geodesic model (SM_GEODESIC_*); flat is walk.h's sm_walk_ray. */
SM_FUNC sm_ray_hit sm_walk_ray_model(const SM_GLOBAL sm_base* bases,
                                     const SM_GLOBAL sm_tet_smooth* smooth,
                                     const SM_GLOBAL SM_INT* face_boundary, SM_INT base_count,
                                     sm_ray_start start, SM_INT max_steps, SM_INT model) {
  if (model == SM_GEODESIC_FLAT)
    return sm_walk_ray(bases, face_boundary, base_count, start, max_steps);
  sm_ray ray;
  sm_ray_init(&ray, start, base_count);
  while (sm_walk_continues(&ray, max_steps))
    sm_walk_step_smooth(bases, smooth, face_boundary, &ray, model);
  return sm_ray_result(&ray);
}
