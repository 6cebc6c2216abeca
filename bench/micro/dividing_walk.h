/* The division-based exit selection and passage that the production kernel (walk.h) replaced
 * with division-free versions, and a walk step and walk built on them: the micro-benchmarks'
 * baseline, measured in the same run as the production code. Include after walk.h, inside the
 * same namespace and with the same SM_REAL; like walk.h it has no include guard. */

/* One division per candidate face; otherwise sm_select_exit's rules (same order, same ties). */
SM_FUNC SM_INT sm_select_exit_dividing(sm_vec3 p, sm_vec3 d, SM_REAL* t_exit) {
  SM_REAL weight[4];
  SM_REAL rate[4];
  weight[SM_EXIT_BASE] = p.w;
  rate[SM_EXIT_BASE] = d.w;
  weight[SM_EXIT_PAIR] = p.v;
  rate[SM_EXIT_PAIR] = d.v;
  weight[SM_EXIT_PREV_PAIR] = p.u;
  rate[SM_EXIT_PREV_PAIR] = d.u;
  weight[SM_EXIT_NEXT_PAIR] = (SM_REAL)1 - p.u - p.v - p.w;
  rate[SM_EXIT_NEXT_PAIR] = -(d.u + d.v + d.w);
  SM_INT best = -1;
  SM_REAL best_t = SM_INFINITY;
  for (SM_INT f = 0; f < 4; ++f) {
    if (rate[f] < (SM_REAL)0) {
      const SM_REAL t = weight[f] > (SM_REAL)0 ? -weight[f] / rate[f] : (SM_REAL)0;
      if (t < best_t) {
        best_t = t;
        best = f;
      }
    }
  }
  *t_exit = best_t;
  return best;
}

/* The plain back-substitution into the neighbour's frame: three dependent divisions. */
SM_FUNC sm_vec3 sm_direction_passage_dividing(const SM_GLOBAL sm_base* crossed,
                                              const SM_GLOBAL sm_base* cpair, sm_vec3 d) {
  const sm_vec3 c = sm_to_cartesian(crossed, d);
  return sm_to_barycentric(cpair, sm_vec(-c.u, c.v, -c.w));
}

/* sm_walk_step with the two dividing pieces above. */
SM_FUNC void sm_walk_step_dividing(const SM_GLOBAL sm_base* bases,
                                   const SM_GLOBAL SM_INT* face_boundary, sm_ray* ray) {
  ray->steps += 1;
  SM_REAL t;
  const SM_INT exit_face = sm_select_exit_dividing(ray->pos, ray->dir, &t);
  if (exit_face < 0 || !SM_ISFINITE(t)) {
    ray->status = SM_STATUS_DEGENERATE;
    return;
  }
  const SM_GLOBAL sm_base* b = &bases[ray->base];
  ray->length += t * sm_cartesian_norm(b, ray->dir);
  sm_vec3 p =
      sm_vec(ray->pos.u + t * ray->dir.u, ray->pos.v + t * ray->dir.v, ray->pos.w + t * ray->dir.w);
  sm_vec3 d = ray->dir;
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
  const SM_INT slot = ray->base % 12;
  const SM_INT h = ray->base - slot + sm_exit_slot[4 * slot + exit_face];
  p = sm_clamp_to_face(p);
  const SM_INT next_base = bases[h].cpair;
  if (next_base < 0) {
    ray->pos = p;
    ray->dir = d;
    ray->base = h;
    ray->boundary = face_boundary[h / 3];
    ray->status = SM_STATUS_BOUNDARY;
    return;
  }
  d = sm_direction_passage_dividing(&bases[h], &bases[next_base], d);
  ray->pos = sm_position_passage(p);
  ray->dir = d;
  ray->base = next_base;
  ray->crossings += 1;
  if (!(d.w > (SM_REAL)0) || !SM_ISFINITE(d.u) || !SM_ISFINITE(d.v))
    ray->status = SM_STATUS_DEGENERATE;
}

SM_FUNC sm_ray_hit sm_walk_ray_dividing(const SM_GLOBAL sm_base* bases,
                                        const SM_GLOBAL SM_INT* face_boundary, SM_INT base_count,
                                        sm_ray_start start, SM_INT max_steps) {
  sm_ray ray;
  sm_ray_init(&ray, start, base_count);
  while (sm_walk_continues(&ray, max_steps)) sm_walk_step_dividing(bases, face_boundary, &ray);
  return sm_ray_result(&ray);
}
