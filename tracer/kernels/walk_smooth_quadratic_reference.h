/* The smooth-quadratic step evaluated the straightforward way, as the kernel did before its cost
 * work (docs/performance.md, "Smooth-quadratic step"): the P2 field at all ten nodes and all four
 * tangent rows at both ends of every step, the lifted turn with its divisions one after another,
 * and no normal carried from step to step. Kept for the host only, as the reference that
 * smooth_quadratic_test checks walk_smooth_quadratic.h's step against (equal to rounding) and the
 * baseline of the micro-benchmark; walk.cl does not include it. Included after
 * walk_smooth_quadratic.h in a namespace with SM_REAL defined (no include guard, as the kernel's
 * own headers). */

/* The field at barycentric position p of slot `slot`: all ten shape values, the weights scattered
 * to the tet's local vertices, every tangent row summed. */
SM_FUNC SM_REAL sm_reference_normal_quadratic(const SM_GLOBAL sm_tet_smooth_quadratic* s,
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

/* The lifted turn from the field's normal at p0 to its normal at p1 (both evaluated here). */
SM_FUNC sm_vec3 sm_reference_turn_quadratic(const SM_GLOBAL sm_base* b,
                                            const SM_GLOBAL sm_tet_smooth_quadratic* s, SM_INT slot,
                                            sm_vec3 p0, sm_vec3 p1, sm_vec3 d,
                                            SM_REAL* normal_part) {
  sm_vec3 ta, tb;
  const SM_REAL alpha_a = sm_reference_normal_quadratic(s, slot, p0, &ta);
  const SM_REAL alpha_b = sm_reference_normal_quadratic(s, slot, p1, &tb);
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

/* One step, as sm_walk_step_smooth_quadratic but with the reference turn (the ray's carried
 * normal is neither read nor written), unturned tets crossed as there (sm_quadratic_motion). */
SM_FUNC void sm_reference_step_quadratic(const SM_GLOBAL sm_base* bases,
                                         const SM_GLOBAL sm_tet_smooth_quadratic* smooth,
                                         const SM_GLOBAL SM_INT* face_boundary, sm_ray* ray) {
  const SM_INT slot = ray->base % 12;
  const SM_GLOBAL sm_tet_smooth_quadratic* s = &smooth[ray->base / 12];
  const SM_INT turns = s->normal[0] > (SM_REAL)0;
  if (!turns && !(s->normal[0] < (SM_REAL)0)) {
    ray->out_of_plane = (SM_REAL)0;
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
  sm_vec3 d = turns ? sm_reference_turn_quadratic(b, s, slot, ray->pos, p, ray->dir, &normal_part)
                    : ray->dir;
  if (exit_face == SM_EXIT_PREV_PAIR) {
    p = sm_position_to_prev(p);
  } else if (exit_face == SM_EXIT_NEXT_PAIR) {
    p = sm_position_to_next(p);
  }
  if (exit_face != SM_EXIT_BASE) p = sm_position_to_pair(p);
  d = sm_direction_to_exit(exit_face, d);
  const SM_INT h = ray->base - slot + sm_exit_slot[4 * slot + exit_face];
  p = sm_clamp_to_face(p);
  if (turns && !(d.w < (SM_REAL)0)) {
    ray->pos = p;
    ray->dir = d;
    ray->base = h;
    return;
  }
  const SM_INT next_base = bases[h].cpair;
  if (next_base < 0) {
    ray->pos = p;
    ray->dir = d;
    ray->base = h;
    ray->boundary = face_boundary[h / 3];
    ray->status = SM_STATUS_BOUNDARY;
    return;
  }
  const SM_GLOBAL sm_base* crossed = &bases[h];
  const SM_GLOBAL sm_base* cpair = &bases[next_base];
  const SM_INT face = (h % 12) / 3;
  const sm_vec3 c = sm_to_cartesian(crossed, d);
  const SM_REAL w = -crossed->k_ratio * s->hinge_cos[face] * d.w + normal_part * s->hinge_sin[face];
  const SM_REAL v = (c.v - cpair->j * w) * cpair->inv_h;
  const SM_REAL u = (-c.u - cpair->g * v - cpair->i * w) * cpair->inv_d;
  ray->out_of_plane = w > (SM_REAL)0
                          ? normal_part * s->hinge_cos[face] + c.w * s->hinge_sin[face] * cpair->k
                          : (SM_REAL)0;
  d = w > (SM_REAL)0 ? sm_vec(u, v, w) : sm_direction_passage(crossed, cpair, d);
  ray->pos = sm_position_passage(p);
  ray->dir = d;
  ray->base = next_base;
  ray->crossings += 1;
  if (!(d.w > (SM_REAL)0) || !SM_ISFINITE(d.u) || !SM_ISFINITE(d.v))
    ray->status = SM_STATUS_DEGENERATE;
}
