/* The quadratic-normal variant of the smooth geodesic model (docs/tracer.md, "Smooth geodesics",
 * "Quadratic normals"): walk_smooth.h's step with the linearly interpolated vertex normals
 * replaced by a quadratic (P2) normal field, from the 4 vertex normals and 6 edge-midpoint
 * normals of each tet (the midpoint normals evaluated from the space's own definition at the
 * edge's chart midpoint). Included after walk_smooth.h, in the same C subset and with the same
 * SM_REAL; no include guard for the same reason. The CPU walkers and walk.cl (one ray per
 * work-item and several in flight) both use it.
 *
 * Nodes k = 0..3 are the tet's local vertices, k = 4..9 the midpoints of its edges (0,1), (0,2),
 * (0,3), (1,2), (1,3), (2,3). Each node's unit normal is stored as walk_smooth.h stores a vertex
 * normal: normal[k] its component along the tet's facet normal N, tangent[10 j + k] the weight
 * change at local vertex j of its tangential part. At weights l the field is
 *   n(l) = sum_k phi_k(l) n_k,  phi_i = l_i (2 l_i - 1) (vertices),  phi_ij = 4 l_i l_j (edges),
 * unnormalised (the turn normalises it). On a face the field depends only on the face's three
 * vertex and three edge nodes, which both tets share, so it is continuous across faces and the
 * turns telescope as in the linear model. The hinges are walk_smooth.h's. normal[0] == 0 marks a
 * tet that walks flat (a vertex without a normal, or no records at all).
 *
 * normal[0] == SM_QUADRATIC_UNTURNED marks a tet whose own 3-plane is too far from the space's
 * normals for the field (a node's normal less than ~6 degrees from lying in the tet's 3-plane:
 * the slivers at the black hole's horizon, whose plane nearly contains the normal there, so that
 * the tangent direction along the facet normal N has no image in the tet). The ray crosses it
 * unturned: its R^4 tangent S stays what the passage into the tet made it, the in-tet direction
 * D plus the component sigma along N that the projection onto the tet's plane left out (sm_ray's
 * out_of_plane), and it leaves through the hinges with sigma as a smooth tet's turn leaves with
 * its normal part. Inside, the position moves along S's chart direction, not along D (which there
 * is a small remainder of S, pointing anywhere: at the horizon, down into it): tangent[4 j + i]
 * is the weight change at local vertex j of the chart direction of vertex i's R^4 position, and
 * tangent[16 + j] that of N (the host's least-squares inverse of the space's Jacobian over the
 * tet). Walking such a tet flat instead moves along D and unfolds D alone at the faces, which
 * throws rays that pass the horizon's slivers into the horizon. */

typedef struct {
  SM_REAL normal[10];
  SM_REAL tangent[40];
  SM_REAL hinge_cos[4];
  SM_REAL hinge_sin[4];
} sm_tet_smooth_quadratic;

/* The model code of the quadratic field (beside walk_smooth.h's SM_GEODESIC_*). */
#define SM_GEODESIC_SMOOTH_QUADRATIC 3
/* normal[0] of a tet the ray crosses unturned (above). */
#define SM_QUADRATIC_UNTURNED (-1)

/* The quadratic field at barycentric position p of slot `slot`: its component along the facet
 * normal (returned) and its tangential part as a barycentric direction of the slot. */
SM_FUNC SM_REAL sm_interpolated_normal_quadratic(const SM_GLOBAL sm_tet_smooth_quadratic* s,
                                                 SM_INT slot, sm_vec3 p, sm_vec3* tangent) {
  SM_REAL l[4];
  l[sm_slot_vertices[4 * slot + 0]] = (SM_REAL)1 - p.u - p.v - p.w;
  l[sm_slot_vertices[4 * slot + 1]] = p.u;
  l[sm_slot_vertices[4 * slot + 2]] = p.v;
  l[sm_slot_vertices[4 * slot + 3]] = p.w;
  SM_REAL phi[10];
  for (SM_INT i = 0; i < 4; ++i) phi[i] = l[i] * ((SM_REAL)2 * l[i] - (SM_REAL)1);
  phi[4] = (SM_REAL)4 * l[0] * l[1];
  phi[5] = (SM_REAL)4 * l[0] * l[2];
  phi[6] = (SM_REAL)4 * l[0] * l[3];
  phi[7] = (SM_REAL)4 * l[1] * l[2];
  phi[8] = (SM_REAL)4 * l[1] * l[3];
  phi[9] = (SM_REAL)4 * l[2] * l[3];
  SM_REAL alpha = (SM_REAL)0;
  SM_REAL t[4] = {(SM_REAL)0, (SM_REAL)0, (SM_REAL)0, (SM_REAL)0};
  for (SM_INT k = 0; k < 10; ++k) {
    alpha += phi[k] * s->normal[k];
    for (SM_INT j = 0; j < 4; ++j) t[j] += phi[k] * s->tangent[10 * j + k];
  }
  *tangent = sm_vec(t[sm_slot_vertices[4 * slot + 1]], t[sm_slot_vertices[4 * slot + 2]],
                    t[sm_slot_vertices[4 * slot + 3]]);
  return alpha;
}

/* walk_smooth.h's lifted turn (sm_smooth_turn with SM_GEODESIC_SMOOTH), from the quadratic
 * field's normal at p0 to its normal at p1. */
SM_FUNC sm_vec3 sm_smooth_turn_quadratic(const SM_GLOBAL sm_base* b,
                                         const SM_GLOBAL sm_tet_smooth_quadratic* s, SM_INT slot,
                                         sm_vec3 p0, sm_vec3 p1, sm_vec3 d, SM_REAL* normal_part) {
  sm_vec3 ta, tb;
  const SM_REAL alpha_a = sm_interpolated_normal_quadratic(s, slot, p0, &ta);
  const SM_REAL alpha_b = sm_interpolated_normal_quadratic(s, slot, p1, &tb);
  const sm_vec3 ca = sm_to_cartesian(b, ta);
  const sm_vec3 cb = sm_to_cartesian(b, tb);
  const sm_vec3 cd = sm_to_cartesian(b, d);
  const SM_REAL inv_a = (SM_REAL)1 / SM_SQRT(alpha_a * alpha_a + sm_dot3(ca, ca));
  const SM_REAL inv_b = (SM_REAL)1 / SM_SQRT(alpha_b * alpha_b + sm_dot3(cb, cb));
  const SM_REAL ta_d = sm_dot3(ca, cd);
  const SM_REAL sigma = -ta_d / alpha_a;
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

/* The barycentric direction (slot `slot`) along which an unturned tet's ray with in-tet
 * direction d and out-of-plane part sigma moves: the chart direction of S = D + sigma N. */
SM_FUNC sm_vec3 sm_unturned_motion(const SM_GLOBAL sm_tet_smooth_quadratic* s, SM_INT slot,
                                   sm_vec3 d, SM_REAL sigma) {
  SM_REAL weight[4];
  weight[sm_slot_vertices[4 * slot + 0]] = -(d.u + d.v + d.w);
  weight[sm_slot_vertices[4 * slot + 1]] = d.u;
  weight[sm_slot_vertices[4 * slot + 2]] = d.v;
  weight[sm_slot_vertices[4 * slot + 3]] = d.w;
  SM_REAL m[4];
  for (SM_INT j = 0; j < 4; ++j) {
    m[j] = sigma * s->tangent[16 + j];
    for (SM_INT i = 0; i < 4; ++i) m[j] += s->tangent[4 * j + i] * weight[i];
  }
  return sm_vec(m[sm_slot_vertices[4 * slot + 1]], m[sm_slot_vertices[4 * slot + 2]],
                m[sm_slot_vertices[4 * slot + 3]]);
}

/* The direction a quadratic step from `ray` moves its position along: the ray's own, or in an
 * unturned tet sm_unturned_motion's. */
SM_FUNC sm_vec3 sm_quadratic_motion(const SM_GLOBAL sm_tet_smooth_quadratic* s, const sm_ray* ray) {
  if (!(s->normal[0] < (SM_REAL)0)) return ray->dir;
  return sm_unturned_motion(s, ray->base % 12, ray->dir, ray->out_of_plane);
}

/* One step: walk_smooth.h's sm_walk_step_smooth (same grazing and passage rules) with the
 * quadratic turn. A tet marked flat takes walk.h's step unchanged; one marked unturned keeps the
 * direction and the out-of-plane part it came in with. Every passage through a hinge leaves the
 * ray the component of its tangent along the new tet's facet normal (out_of_plane). */
SM_FUNC void sm_walk_step_smooth_quadratic(const SM_GLOBAL sm_base* bases,
                                           const SM_GLOBAL sm_tet_smooth_quadratic* smooth,
                                           const SM_GLOBAL SM_INT* face_boundary, sm_ray* ray) {
  SM_CHECK_INDEX(ray->base, ray->base_count, "base");
  const SM_INT slot = ray->base % 12;
  const SM_INT tet = ray->base / 12;
  const SM_GLOBAL sm_tet_smooth_quadratic* s = &smooth[tet];
  const SM_INT turns = s->normal[0] > (SM_REAL)0;
  if (!turns && !(s->normal[0] < (SM_REAL)0)) {
    ray->out_of_plane = (SM_REAL)0; /* the flat passage unfolds the in-tet direction alone */
    sm_walk_step(bases, face_boundary, ray);
    return;
  }
  ray->steps += 1;
  SM_REAL t;
  const sm_vec3 motion = sm_quadratic_motion(s, ray);
  const SM_INT exit_face = sm_select_exit(ray->pos, motion, &t);
  if (exit_face < 0 || !SM_ISFINITE(t)) {
    ray->status = SM_STATUS_DEGENERATE;
    return;
  }
  const SM_GLOBAL sm_base* b = &bases[ray->base];
  SM_REAL speed = sm_cartesian_norm(b, ray->dir);
  if (!turns) {
    /* |S| = |D + sigma N|, the length per unit of t along the motion. */
    speed = SM_SQRT(speed * speed + ray->out_of_plane * ray->out_of_plane);
    if (ray->max_length > (SM_REAL)0) {
      const sm_vec3 d = ray->dir;
      ray->dir = motion;
      const SM_INT stopped = sm_stop_at_length_speed(ray, t, speed);
      ray->dir = d;
      if (stopped) return;
    }
  } else if (sm_stop_at_length(b, ray, t)) {
    return;
  }
  ray->length += t * speed;
  sm_vec3 p =
      sm_vec(ray->pos.u + t * motion.u, ray->pos.v + t * motion.v, ray->pos.w + t * motion.w);
  SM_REAL normal_part = ray->out_of_plane;
  sm_vec3 d =
      turns ? sm_smooth_turn_quadratic(b, s, slot, ray->pos, p, ray->dir, &normal_part) : ray->dir;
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
  /* Grazing (the turn carried the direction back into the tet): the walk goes on inside it. An
   * unturned tet's exit face is the motion's, which its direction need not point out of; it
   * crosses, through the hinge or else unfolded. */
  if (turns && !(d.w < (SM_REAL)0)) {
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
  const SM_GLOBAL sm_base* crossed = &bases[h];
  const SM_GLOBAL sm_base* cpair = &bases[next_base];
  const SM_INT face = (h % 12) / 3;
  const sm_vec3 c = sm_to_cartesian(crossed, d);
  const SM_REAL hinge_cos = s->hinge_cos[face];
  const SM_REAL hinge_sin = s->hinge_sin[face];
  const SM_REAL w = -crossed->k_ratio * hinge_cos * d.w + normal_part * hinge_sin;
  const SM_REAL v = (c.v - cpair->j * w) * cpair->inv_h;
  const SM_REAL u = (-c.u - cpair->g * v - cpair->i * w) * cpair->inv_d;
  /* The tangent's component along the neighbour's facet normal N' = cos N - sin' m, as
   * walk_smooth.h carries a normal: alpha cos + z sin' (z the Cartesian out-of-face part, sin' =
   * hinge_sin k'). The flat unfolding below keeps none. */
  ray->out_of_plane =
      w > (SM_REAL)0 ? normal_part * hinge_cos + c.w * hinge_sin * cpair->k : (SM_REAL)0;
  d = w > (SM_REAL)0 ? sm_vec(u, v, w) : sm_direction_passage(crossed, cpair, d);
  ray->pos = sm_position_passage(p);
  ray->dir = d;
  ray->base = next_base;
  ray->crossings += 1;
  if (!(d.w > (SM_REAL)0) || !SM_ISFINITE(d.u) || !SM_ISFINITE(d.v))
    ray->status = SM_STATUS_DEGENERATE;
}
