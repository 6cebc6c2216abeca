/* The geodesic walk through a space-mesh, written once in the C subset shared by OpenCL C and
 * C++ (see walk_common.h for the macro layer). SM_REAL must be defined (float or double) before
 * inclusion. The host includes this file once per precision, inside a separate namespace, so it
 * deliberately has no include guard.
 *
 * Frames (docs/tracer.md): a base is a half-edge a->b of face (a,b,c) of a tet whose fourth
 * vertex (apex) is e. In its local Cartesian frame a = 0, b = (d,0,0), c = (g,h,0), e = (i,j,k)
 * with d, h, k > 0. A barycentric triple (u,v,w) holds the weights of b, c and e; the weight of a
 * is 1-u-v-w. A direction (du,dv,dw) is a combination of the edge vectors b-a, c-a, e-a, so its
 * implied weight change at a is -(du+dv+dw). */

typedef struct {
  SM_REAL d;       /* x of b */
  SM_REAL g, h;    /* x, y of c */
  SM_REAL i, j, k; /* x, y, z of the apex e */
  /* Precomputed so that a passage needs no division (walk time is bound by the dependent chain
   * of divisions otherwise): 1/d and 1/h of this frame, and k / k' with k' the apex height of
   * the cpair frame across the base face (0 on the boundary). */
  SM_REAL inv_d, inv_h, k_ratio;
  SM_INT cpair; /* b->a in the face-adjacent tet (same face, opposite orientation), or -1 */
} sm_base;

/* next (b->c), prev (c->a) and pair (b->a in the other face of the tet holding edge ab) are not
 * stored: every base of tet t is 12 t + slot, and the loader checks that every mesh uses this
 * fixed layout (validate_packed_mesh), so they are slots of the same tet. The packed bases keep
 * them as indices (docs/bases_format.md); tests check these tables against them. */
SM_CONSTANT SM_INT sm_slot_next[12] = {1, 2, 0, 4, 5, 3, 7, 8, 6, 10, 11, 9};
SM_CONSTANT SM_INT sm_slot_prev[12] = {2, 0, 1, 5, 3, 4, 8, 6, 7, 11, 9, 10};
SM_CONSTANT SM_INT sm_slot_pair[12] = {10, 4, 7, 8, 1, 9, 11, 2, 3, 5, 0, 6};
/* The slot whose base face is exit face f (SM_EXIT_*) of slot s, at 4 s + f: s itself, pair(s),
 * pair(prev(s)) and pair(next(s)). */
SM_CONSTANT SM_INT sm_exit_slot[48] = {0, 10, 7, 4,  1, 4, 10, 7, 2,  7,  4, 10, 3,  8, 9,  1,
                                       4, 1,  8, 9,  5, 9, 1,  8, 6,  11, 3, 2,  7,  2, 11, 3,
                                       8, 3,  2, 11, 9, 5, 6,  0, 10, 0,  5, 6,  11, 6, 0,  5};

SM_FUNC SM_INT sm_next(SM_INT base) {
  return base - base % 12 + sm_slot_next[base % 12];
}
SM_FUNC SM_INT sm_prev(SM_INT base) {
  return base - base % 12 + sm_slot_prev[base % 12];
}
SM_FUNC SM_INT sm_pair(SM_INT base) {
  return base - base % 12 + sm_slot_pair[base % 12];
}

typedef struct {
  SM_REAL u, v, w;
} sm_vec3;

/* A ray as the host hands it over: a base and a barycentric position and direction in it. */
typedef struct {
  SM_REAL u, v, w;
  SM_REAL du, dv, dw;
  SM_INT base;
  SM_INT padding; /* keeps the layout identical on host and device */
  /* The walk ends (status length) at this geodesic length; <= 0: no bound. Last, so that a
   * start written as {u, v, w, du, dv, dw, base} has none. */
  SM_REAL max_length;
} sm_ray_start;

/* What a walk ends with: the base it stopped in, the barycentric position in that base (on the
 * base face when status is boundary), the barycentric direction there (at a boundary: arriving
 * at the exit face, in the exit base's frame), the geodesic length and the counters. */
typedef struct {
  SM_REAL u, v, w;
  SM_REAL du, dv, dw;
  SM_REAL length;
  SM_INT base;
  SM_INT status;
  SM_INT crossings; /* interior faces passed through */
  SM_INT boundary;  /* boundary id of the exit face, or -1 */
  SM_INT steps;     /* tets visited (exit selections made) */
  SM_INT padding;
} sm_ray_hit;

/* The running state of one ray (private to a work-item; never in a shared buffer). */
typedef struct {
  sm_vec3 pos;
  sm_vec3 dir;
  SM_REAL length;
  SM_REAL max_length; /* from sm_ray_start; <= 0: no bound */
  SM_INT base;
  SM_INT status;
  SM_INT crossings;
  SM_INT boundary;
  SM_INT steps;
  SM_INT base_count; /* for SM_CHECK_INDEX in bounds-checked host builds */
  /* The smooth model's entry normal (walk_smooth.h), carried from the previous tet's exit so
   * that a step interpolates the normal once: its tangential part as a barycentric direction of
   * `base` and in the Cartesian frame of `base`, its component along the tet's facet normal, and
   * the reciprocal of its length. normal_alpha <= 0: none carried (the step interpolates it). */
  sm_vec3 normal_t;
  sm_vec3 normal_c;
  SM_REAL normal_alpha;
  SM_REAL normal_inv;
  /* The quadratic model's component of the ray's tangent along the facet normal of `base`, as
   * the last passage left it out of the in-tet direction (walk_smooth_quadratic.h): a tet whose
   * normals are unusable carries it across unturned. 0 after a start or a flat passage. */
  SM_REAL out_of_plane;
} sm_ray;

SM_FUNC sm_vec3 sm_vec(SM_REAL u, SM_REAL v, SM_REAL w) {
  sm_vec3 r;
  r.u = u;
  r.v = v;
  r.w = w;
  return r;
}

/* Barycentric direction or position -> local Cartesian (x, y, z) in the frame of `b`. */
SM_FUNC sm_vec3 sm_to_cartesian(const SM_GLOBAL sm_base* b, sm_vec3 p) {
  return sm_vec(b->d * p.u + b->g * p.v + b->i * p.w, b->h * p.v + b->j * p.w, b->k * p.w);
}

/* Local Cartesian -> barycentric in the frame of `b`: back-substitution of the triangular map. */
SM_FUNC sm_vec3 sm_to_barycentric(const SM_GLOBAL sm_base* b, sm_vec3 c) {
  const SM_REAL w = c.w / b->k;
  const SM_REAL v = (c.v - b->j * w) / b->h;
  const SM_REAL u = (c.u - b->g * v - b->i * w) / b->d;
  return sm_vec(u, v, w);
}

SM_FUNC SM_REAL sm_cartesian_norm(const SM_GLOBAL sm_base* b, sm_vec3 dir) {
  const sm_vec3 c = sm_to_cartesian(b, dir);
  return SM_SQRT(c.u * c.u + c.v * c.v + c.w * c.w);
}

/* Frame rotations inside one tet. They only permute the four vertex weights: the base a->b
 * (face a,b,c; apex e) has weights (a,b,c,e) = (1-u-v-w, u, v, w).
 *   next = b->c (face b,c,a; apex e): (u,v,w) <- (c, a, e)
 *   prev = c->a (face c,a,b; apex e): (u,v,w) <- (a, b, e)
 *   pair = b->a (face b,a,e; apex c): (u,v,w) <- (a, e, c)
 * Directions are weight changes summing to zero, so the weight change at a is -(du+dv+dw). */
SM_FUNC sm_vec3 sm_position_to_next(sm_vec3 p) {
  return sm_vec(p.v, (SM_REAL)1 - p.u - p.v - p.w, p.w);
}
SM_FUNC sm_vec3 sm_position_to_prev(sm_vec3 p) {
  return sm_vec((SM_REAL)1 - p.u - p.v - p.w, p.u, p.w);
}
SM_FUNC sm_vec3 sm_position_to_pair(sm_vec3 p) {
  return sm_vec((SM_REAL)1 - p.u - p.v - p.w, p.w, p.v);
}
SM_FUNC sm_vec3 sm_direction_to_next(sm_vec3 d) {
  return sm_vec(d.v, -d.u - d.v - d.w, d.w);
}
SM_FUNC sm_vec3 sm_direction_to_prev(sm_vec3 d) {
  return sm_vec(-d.u - d.v - d.w, d.u, d.w);
}
SM_FUNC sm_vec3 sm_direction_to_pair(sm_vec3 d) {
  return sm_vec(-d.u - d.v - d.w, d.w, d.v);
}

/* Frame passage across the base face into cpair (b->a in the neighbour, same third vertex c).
 * The shared triangle is congruent on both sides, so the neighbour's frame is this frame turned
 * half a revolution about the line x = d/2 in the face plane: x -> d - x, y -> y, z -> -z (the
 * neighbour's apex lies on the other side of the face). Positions on the face therefore go
 * (u, v, 0) -> (1-u-v, v, 0); Cartesian directions go (x, y, z) -> (-x, y, -z). */
SM_FUNC sm_vec3 sm_position_passage(sm_vec3 p) {
  return sm_vec((SM_REAL)1 - p.u - p.v, p.v, (SM_REAL)0);
}
SM_FUNC sm_vec3 sm_direction_passage(const SM_GLOBAL sm_base* crossed,
                                     const SM_GLOBAL sm_base* cpair, sm_vec3 d) {
  const sm_vec3 c = sm_to_cartesian(crossed, d);
  /* The back-substitution of sm_to_barycentric, division-free: -z / k' = -(k / k') d.w, and the
   * shared face has the same h and d on both sides. */
  const SM_REAL w = -crossed->k_ratio * d.w;
  const SM_REAL v = (c.v - cpair->j * w) * cpair->inv_h;
  const SM_REAL u = (-c.u - cpair->g * v - cpair->i * w) * cpair->inv_d;
  return sm_vec(u, v, w);
}

/* Door-out selection: which face the ray leaves through and after what parameter t. Candidate
 * faces are those whose weight decreases along the ray (negative rate); the door-in face has a
 * positive rate after a passage and so is never chosen again. Weights that are slightly negative
 * from rounding count as zero, so t >= 0. Ties (the ray meets an edge or a vertex) go to the
 * first face in the fixed order SM_EXIT_BASE, PAIR, PREV_PAIR, NEXT_PAIR: deterministic, and any
 * face incident on the edge or vertex is a valid door. Returns -1 if no weight decreases (a zero
 * or non-finite direction). */
SM_FUNC SM_INT sm_select_exit(sm_vec3 p, sm_vec3 d, SM_REAL* t_exit) {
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
  /* The candidate with the smallest t = weight / -rate, compared by cross-multiplication
   * (both denominators are positive) so that only the winner costs a division. */
  SM_INT best = -1;
  SM_REAL best_weight = (SM_REAL)0, best_rate = (SM_REAL)0;
  for (SM_INT f = 0; f < 4; ++f) {
    if (rate[f] < (SM_REAL)0) {
      const SM_REAL w = weight[f] > (SM_REAL)0 ? weight[f] : (SM_REAL)0;
      if (best < 0 || w * best_rate > best_weight * rate[f]) {
        best = f;
        best_weight = w;
        best_rate = rate[f];
      }
    }
  }
  *t_exit = best < 0 ? SM_INFINITY : best_weight / -best_rate;
  return best;
}

/* Puts a position that rounding pushed slightly outside the face triangle back into it. */
SM_FUNC sm_vec3 sm_clamp_to_face(sm_vec3 p) {
  SM_REAL u = p.u > (SM_REAL)0 ? p.u : (SM_REAL)0;
  SM_REAL v = p.v > (SM_REAL)0 ? p.v : (SM_REAL)0;
  const SM_REAL sum = u + v;
  if (sum > (SM_REAL)1) {
    u = u / sum;
    v = v / sum;
  }
  return sm_vec(u, v, (SM_REAL)0);
}

SM_FUNC void sm_ray_init(sm_ray* ray, sm_ray_start start, SM_INT base_count) {
  ray->pos = sm_vec(start.u, start.v, start.w);
  ray->dir = sm_vec(start.du, start.dv, start.dw);
  ray->base = start.base;
  ray->length = (SM_REAL)0;
  ray->max_length = start.max_length;
  ray->crossings = 0;
  ray->boundary = -1;
  ray->steps = 0;
  ray->status = SM_STATUS_RUNNING;
  ray->base_count = base_count;
  ray->normal_t = sm_vec((SM_REAL)0, (SM_REAL)0, (SM_REAL)0);
  ray->normal_c = ray->normal_t;
  ray->normal_alpha = (SM_REAL)0;
  ray->normal_inv = (SM_REAL)0;
  ray->out_of_plane = (SM_REAL)0;
  if (start.base < 0 || start.base >= base_count) ray->status = SM_STATUS_DEGENERATE;
}

/* Ends the walk inside the current tet where its length reaches max_length, when that comes
 * no later than parameter t (the exit face): the ray moves there along its direction, in the
 * same base, with status length. `speed` is the direction's Cartesian norm (geodesic length per
 * unit of t), however the layout finds it. */
SM_FUNC SM_INT sm_stop_at_length_speed(sm_ray* ray, SM_REAL t, SM_REAL speed) {
  const SM_REAL left = ray->max_length - ray->length;
  if (!(t * speed >= left)) return 0;
  const SM_REAL s = left > (SM_REAL)0 ? left / speed : (SM_REAL)0;
  ray->pos =
      sm_vec(ray->pos.u + s * ray->dir.u, ray->pos.v + s * ray->dir.v, ray->pos.w + s * ray->dir.w);
  ray->length = ray->max_length;
  ray->status = SM_STATUS_LENGTH;
  return 1;
}

/* sm_stop_at_length_speed in base b's frame. Both geodesic models and the object walk call it
 * before they add a segment's length, so a closed space's rays end by length wherever they
 * are. */
SM_FUNC SM_INT sm_stop_at_length(const SM_GLOBAL sm_base* b, sm_ray* ray, SM_REAL t) {
  if (!(ray->max_length > (SM_REAL)0)) return 0;
  return sm_stop_at_length_speed(ray, t, sm_cartesian_norm(b, ray->dir));
}

/* The parts of a flat step that do not depend on how the frames are stored, shared with the
 * compact layout's step (walk_compact.h). sm_step_select counts the step and picks the exit face
 * and its parameter t (-1, and status degenerate, when there is none). */
SM_FUNC SM_INT sm_step_select(sm_ray* ray, SM_REAL* t) {
  ray->steps += 1;
  const SM_INT exit_face = sm_select_exit(ray->pos, ray->dir, t);
  if (exit_face < 0 || !SM_ISFINITE(*t)) {
    ray->status = SM_STATUS_DEGENERATE;
    return -1;
  }
  return exit_face;
}

/* Moves the ray to its exit face (parameter t) and turns position and direction to the base h
 * whose base face that is, which it returns; *p is then on the face (w = 0 exactly). */
SM_FUNC SM_INT sm_step_to_exit(const sm_ray* ray, SM_INT exit_face, SM_REAL t, sm_vec3* p_out,
                               sm_vec3* d_out) {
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
  *p_out = sm_clamp_to_face(p);
  *d_out = d;
  return ray->base - slot + sm_exit_slot[4 * slot + exit_face];
}

/* Ends the walk on the boundary face of base h, at p with direction d (in h's frame). */
SM_FUNC void sm_step_boundary(const SM_GLOBAL SM_INT* face_boundary, sm_ray* ray, SM_INT h,
                              sm_vec3 p, sm_vec3 d) {
  SM_CHECK_INDEX(h / 3, ray->base_count / 3, "face_boundary index");
  ray->pos = p;
  ray->dir = d;
  ray->base = h;
  ray->boundary = face_boundary[h / 3];
  ray->status = SM_STATUS_BOUNDARY;
}

/* Enters next_base across the face: p on the face in the crossed frame, d already passed into
 * next_base's frame. */
SM_FUNC void sm_step_enter(sm_ray* ray, SM_INT next_base, sm_vec3 p, sm_vec3 d) {
  ray->pos = sm_position_passage(p);
  ray->dir = d;
  ray->base = next_base;
  ray->crossings += 1;
  /* After a passage the ray must head into the new tet; anything else means the direction lost
   * all meaning to rounding (e.g. a ray grazing along the face). */
  if (!(d.w > (SM_REAL)0) || !SM_ISFINITE(d.u) || !SM_ISFINITE(d.v))
    ray->status = SM_STATUS_DEGENERATE;
}

/* One step: choose the door-out face, move to it, rotate the frame to a base of that face, then
 * either stop on the boundary or pass into the neighbouring tet. */
SM_FUNC void sm_walk_step(const SM_GLOBAL sm_base* bases, const SM_GLOBAL SM_INT* face_boundary,
                          sm_ray* ray) {
  SM_REAL t;
  const SM_INT exit_face = sm_step_select(ray, &t);
  if (exit_face < 0) return;
  SM_CHECK_INDEX(ray->base, ray->base_count, "base");
  const SM_GLOBAL sm_base* b = &bases[ray->base];
  if (sm_stop_at_length(b, ray, t)) return;
  ray->length += t * sm_cartesian_norm(b, ray->dir);
  sm_vec3 p, d;
  const SM_INT h = sm_step_to_exit(ray, exit_face, t, &p, &d);
  const SM_INT next_base = bases[h].cpair;
  if (next_base < 0) {
    sm_step_boundary(face_boundary, ray, h, p, d);
    return;
  }
  SM_CHECK_INDEX(next_base, ray->base_count, "cpair");
  sm_step_enter(ray, next_base, p, sm_direction_passage(&bases[h], &bases[next_base], d));
}

SM_FUNC sm_ray_hit sm_ray_result(const sm_ray* ray) {
  sm_ray_hit hit;
  hit.u = ray->pos.u;
  hit.v = ray->pos.v;
  hit.w = ray->pos.w;
  hit.du = ray->dir.u;
  hit.dv = ray->dir.v;
  hit.dw = ray->dir.w;
  hit.length = ray->length;
  hit.base = ray->base;
  hit.status = ray->status;
  hit.crossings = ray->crossings;
  hit.boundary = ray->boundary;
  hit.steps = ray->steps;
  hit.padding = 0;
  return hit;
}

/* Whether the walk goes on for another step; a running ray that has made max_steps exit
 * selections becomes max_steps here. Host loops that look at every step use the same rule. */
SM_FUNC SM_INT sm_walk_continues(sm_ray* ray, SM_INT max_steps) {
  if (ray->status != SM_STATUS_RUNNING) return 0;
  if (ray->steps >= max_steps) {
    ray->status = SM_STATUS_MAX_STEPS;
    return 0;
  }
  return 1;
}

/* The whole walk of one ray, up to max_steps exit selections. */
SM_FUNC sm_ray_hit sm_walk_ray(const SM_GLOBAL sm_base* bases,
                               const SM_GLOBAL SM_INT* face_boundary, SM_INT base_count,
                               sm_ray_start start, SM_INT max_steps) {
  sm_ray ray;
  sm_ray_init(&ray, start, base_count);
  while (sm_walk_continues(&ray, max_steps)) sm_walk_step(bases, face_boundary, &ray);
  return sm_ray_result(&ray);
}
