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
 * normal[0] == 0 marks a tet that walks flat (a vertex without a smooth normal, or no chart
 * map for the crossing below).
 *
 * normal[0] == SM_SMOOTH_UNTURNED marks a tet whose vertices all have normals but one of them is
 * more than ~84 degrees from the facet normal (the slivers at the black hole's horizon, whose
 * 3-plane nearly contains the normal there): the ray crosses it unturned, as the quadratic
 * model's unturned tets (walk_smooth_quadratic.h describes the crossing). Its R^4 tangent
 * S = D + sigma N (sigma: sm_ray's out_of_plane) stays what the passage into the tet made it and
 * the position moves along S's chart direction. tangent[4 j + i] then holds the weight change at
 * local vertex j of the chart direction of vertex i's R^4 position, and normal[j] (j = 1..3)
 * that of N (at vertex 0 the negated sum of the three, the weight changes summing to 0).
 *
 * carry: bit f set where the exit normal at face f, turned through the hinge, is the neighbour's
 * own interpolated normal there (the face's three vertices are the same on both sides, and the
 * neighbour's facet normal is the hinge's turn of N), so the step may carry it into the
 * neighbour instead of interpolating it again. Clear at glued faces (copies of vertices may have
 * other normals) and at the boundary. */

typedef struct {
  SM_REAL normal[4];
  SM_REAL tangent[16];
  SM_REAL hinge_cos[4];
  SM_REAL hinge_sin[4];
  SM_INT carry;
} sm_tet_smooth;

/* A unit normal n / |n| of the smooth space at a point of a tet, in the tet's terms: alpha = n.N,
 * t its tangential part as a barycentric direction of a base and c the same in that base's
 * Cartesian frame, inv = 1 / |n|, len = |n| (set where n is interpolated; a normal carried in
 * from the previous step has only inv, which is all the turn reads of its entry normal). */
typedef struct {
  sm_vec3 t;
  sm_vec3 c;
  SM_REAL alpha;
  SM_REAL inv;
  SM_REAL len;
} sm_normal;

/* The geodesic models (the launch's `model` argument). SM_GEODESIC_SMOOTH lifts the in-tet
 * direction to the tangent 3-space of the interpolated normal before turning it (so that the
 * turn carries a smooth tangent vector); SM_GEODESIC_SMOOTH_UNLIFTED turns the in-tet direction
 * itself, the plain rotation-then-projection candidate, kept to measure against. */
#define SM_GEODESIC_FLAT 0
#define SM_GEODESIC_SMOOTH 1
#define SM_GEODESIC_SMOOTH_UNLIFTED 2
/* normal[0] of a tet the ray crosses unturned (above; the quadratic records use the same mark). */
#define SM_SMOOTH_UNTURNED (-1)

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

/* The interpolated normal at p in the frame of `b` (slot `slot`), with its length. */
SM_FUNC sm_normal sm_normal_at(const SM_GLOBAL sm_base* b, const SM_GLOBAL sm_tet_smooth* s,
                               SM_INT slot, sm_vec3 p) {
  sm_normal n;
  n.alpha = sm_interpolated_normal(s, slot, p, &n.t);
  n.c = sm_to_cartesian(b, n.t);
  n.len = SM_SQRT(n.alpha * n.alpha + sm_dot3(n.c, n.c));
  n.inv = (SM_REAL)1 / n.len;
  return n;
}

/* The normal where a smooth step of `ray` starts: the one the previous step carried in, else
 * the interpolated normal at the ray's position. */
SM_FUNC sm_normal sm_entry_normal(const SM_GLOBAL sm_base* b, const SM_GLOBAL sm_tet_smooth* s,
                                  SM_INT slot, const sm_ray* ray) {
  if (!(ray->normal_alpha > (SM_REAL)0)) return sm_normal_at(b, s, slot, ray->pos);
  sm_normal n;
  n.t = ray->normal_t;
  n.c = ray->normal_c;
  n.alpha = ray->normal_alpha;
  n.inv = ray->normal_inv;
  n.len = (SM_REAL)0; /* not carried: the turn reads only the exit normal's */
  return n;
}

/* The turn inside one tet from the unit normal a (at the entry) to b (at the exit), both in the
 * frame of one base: the minimal rotation carrying a to b,
 *   S' = S - ((a+b).S / (1 + a.b)) (a+b) + 2 (a.S) b,
 * applied to the direction S = D + sigma N, with sigma = -(D.a) / (N.a) when lifting (so that
 * a.S = 0), else 0. d is D as a barycentric direction and cd the same in Cartesian terms.
 * Returns S' as its barycentric tangential part (the new direction before the passage) and its
 * component along the facet normal (*normal_part). In terms of the stored (unnormalised)
 * normals n_a, n_b: lifted, a.S = 0 and sigma = -(D.n_a) / (N.n_a) comes from the entry normal
 * alone, and with P = n_a.n_b the coefficient is -(N.n_a (D.n_b) - (D.n_a) N.n_b) g / |n_b|,
 * g = 1 / (N.n_a (|n_b| + P / |n_a|)), so that 1 / |n_b| and g are two divisions side by side
 * on |n_b| rather than one after the other (one ray's steps follow each other: the walk pays
 * their latency). b must be an interpolated normal (b->len set). */
SM_FUNC sm_vec3 sm_smooth_turn_cartesian(const sm_normal* a, const sm_normal* b, sm_vec3 d,
                                         sm_vec3 cd, SM_INT model, SM_REAL* normal_part) {
  const SM_REAL ta_d = sm_dot3(a->c, cd);
  const SM_REAL tb_d = sm_dot3(b->c, cd);
  const SM_REAL ab = a->alpha * b->alpha + sm_dot3(a->c, b->c);
  SM_REAL sigma, xa, xb;
  if (model == SM_GEODESIC_SMOOTH) {
    sigma = -ta_d / a->alpha;
    const SM_REAL g = (SM_REAL)1 / (a->alpha * (b->len + a->inv * ab));
    const SM_REAL x = -(a->alpha * tb_d - ta_d * b->alpha) * g;
    xa = x * a->inv;
    xb = x * b->inv;
  } else {
    sigma = (SM_REAL)0;
    const SM_REAL one_ab = (SM_REAL)1 + a->inv * b->inv * ab;
    const SM_REAL a_s = a->inv * ta_d;
    const SM_REAL x = -(a_s + b->inv * tb_d) / one_ab;
    xa = x * a->inv;
    xb = (x + (SM_REAL)2 * a_s) * b->inv;
  }
  *normal_part = sigma + xa * a->alpha + xb * b->alpha;
  return sm_vec(d.u + xa * a->t.u + xb * b->t.u, d.v + xa * a->t.v + xb * b->t.v,
                d.w + xa * a->t.w + xb * b->t.w);
}

/* sm_smooth_turn_cartesian for a barycentric direction d of base `b`. */
SM_FUNC sm_vec3 sm_smooth_turn(const SM_GLOBAL sm_base* b, const sm_normal* na, const sm_normal* nb,
                               sm_vec3 d, SM_INT model, SM_REAL* normal_part) {
  return sm_smooth_turn_cartesian(na, nb, d, sm_to_cartesian(b, d), model, normal_part);
}

/* The turn between two positions p0, p1 of slot `slot`, both normals interpolated. */
SM_FUNC sm_vec3 sm_smooth_turn_between(const SM_GLOBAL sm_base* b, const SM_GLOBAL sm_tet_smooth* s,
                                       SM_INT slot, sm_vec3 p0, sm_vec3 p1, sm_vec3 d, SM_INT model,
                                       SM_REAL* normal_part) {
  const sm_normal na = sm_normal_at(b, s, slot, p0);
  const sm_normal nb = sm_normal_at(b, s, slot, p1);
  return sm_smooth_turn(b, &na, &nb, d, model, normal_part);
}

/* The slot rotation of walk.h's step to the base of exit face `exit_face`, for a direction. */
SM_FUNC sm_vec3 sm_direction_to_exit(SM_INT exit_face, sm_vec3 d) {
  if (exit_face == SM_EXIT_PREV_PAIR)
    d = sm_direction_to_prev(d);
  else if (exit_face == SM_EXIT_NEXT_PAIR)
    d = sm_direction_to_next(d);
  if (exit_face != SM_EXIT_BASE) d = sm_direction_to_pair(d);
  return d;
}

/* The slot rotation of walk.h's step to the base of exit face `exit_face`, for a position. */
SM_FUNC sm_vec3 sm_position_to_exit(SM_INT exit_face, sm_vec3 p) {
  if (exit_face == SM_EXIT_PREV_PAIR) {
    p = sm_position_to_prev(p);
  } else if (exit_face == SM_EXIT_NEXT_PAIR) {
    p = sm_position_to_next(p);
  }
  if (exit_face != SM_EXIT_BASE) p = sm_position_to_pair(p);
  return p;
}

/* The start of a step through a tet with a normal field (base b): counts the step, picks the
 * exit face along the ray's direction and moves the ray's length to it, giving the exit point *p
 * and the direction D in Cartesian terms *cd (computed once: for the length, as
 * sm_cartesian_norm's sum, and for the turn). Returns the exit face, or -1 where the step ends
 * here (status degenerate, or length inside the tet). */
SM_FUNC SM_INT sm_smooth_step_to_exit(const SM_GLOBAL sm_base* b, sm_ray* ray, sm_vec3* cd,
                                      sm_vec3* p) {
  SM_REAL t;
  const SM_INT exit_face = sm_step_select(ray, &t);
  if (exit_face < 0) return -1;
  if (sm_stop_at_length(b, ray, t)) return -1;
  *cd = sm_to_cartesian(b, ray->dir);
  ray->length += t * SM_SQRT(sm_dot3(*cd, *cd));
  *p =
      sm_vec(ray->pos.u + t * ray->dir.u, ray->pos.v + t * ray->dir.v, ray->pos.w + t * ray->dir.w);
  return exit_face;
}

/* The end of a step of the smooth models, shared by the linear and quadratic fields' steps and
 * the quadratic model's unturned step: the ray is at p on exit face `exit_face` (in the step's
 * slot terms) with direction d and normal part normal_part (its R^4 tangent's component along
 * the tet's facet normal N). Turns p and d to the base h of the exit face, then grazes, stops on
 * the boundary or passes through the hinge into the neighbour. hinge_cos, hinge_sin and carry
 * are the tet record's. exit_normal is the field's normal at p (walk_smooth.h's sm_normal, in
 * the step's slot terms), which goes on in the ray as the next step's entry normal; null for a
 * tet without a field, whose step neither grazes (its exit face is chosen by the motion, which
 * its direction need not point out of) nor carries a normal out (carry must be 0). motion is
 * such a tet's (sm_unturned_motion_of); a smooth step passes its direction, which is not read. */
SM_FUNC void sm_smooth_step_exit(const SM_GLOBAL sm_base* bases,
                                 const SM_GLOBAL SM_INT* face_boundary,
                                 const SM_GLOBAL SM_REAL* hinge_cos_of,
                                 const SM_GLOBAL SM_REAL* hinge_sin_of, SM_INT carry,
                                 const sm_normal* exit_normal, SM_INT exit_face, sm_vec3 p,
                                 sm_vec3 d, SM_REAL normal_part, sm_vec3 motion, sm_ray* ray) {
  const SM_INT slot = ray->base % 12;
  p = sm_clamp_to_face(sm_position_to_exit(exit_face, p));
  d = sm_direction_to_exit(exit_face, d);
  const SM_INT h = ray->base - slot + sm_exit_slot[4 * slot + exit_face];
  const SM_GLOBAL sm_base* crossed = &bases[h];
  /* The exit normal's tangential part in the exit base's barycentric and Cartesian terms. */
  sm_vec3 tn = sm_vec((SM_REAL)0, (SM_REAL)0, (SM_REAL)0);
  sm_vec3 cn = tn;
  SM_REAL alpha = (SM_REAL)0;
  if (exit_normal) {
    tn = sm_direction_to_exit(exit_face, exit_normal->t);
    cn = sm_to_cartesian(crossed, tn);
    alpha = exit_normal->alpha;
    ray->normal_inv = exit_normal->inv;
    if (!(d.w < (SM_REAL)0)) {
      /* The turn carried a ray that met the face almost tangentially back into this tet (in the
       * frame of h, whose base face is the exit face, leaving means d.w < 0): the smooth
       * geodesic grazes the face here without crossing it. It goes on inside this tet, from the
       * face, and the next step picks another exit (a ray stopped here instead was lost as
       * degenerate). */
      ray->pos = p;
      ray->dir = d;
      ray->base = h;
      ray->normal_t = tn;
      ray->normal_c = cn;
      ray->normal_alpha = alpha;
      return;
    }
  }
  const SM_INT next_base = crossed->cpair;
  if (next_base < 0) {
    ray->normal_alpha = (SM_REAL)0;
    sm_step_boundary(face_boundary, ray, h, p, d);
    return;
  }
  SM_CHECK_INDEX(next_base, ray->base_count, "cpair");
  /* The passage of walk.h with the height over the face replaced by the projection onto the
   * neighbour's 3-plane: the out-of-face part -z and the normal part combine through the hinge
   * into the neighbour's height, z' = (-z cos + normal_part sin) (one division folded into
   * hinge_sin on the host, and k / k' into the kernel base's k_ratio). */
  const SM_GLOBAL sm_base* cpair = &bases[next_base];
  const SM_INT face = (h % 12) / 3;
  const SM_REAL hinge_cos = hinge_cos_of[face];
  const SM_REAL hinge_sin = hinge_sin_of[face];
  const SM_REAL k_cos = crossed->k_ratio * hinge_cos;
  const sm_vec3 c = sm_to_cartesian(crossed, d);
  const SM_REAL w = -k_cos * d.w + normal_part * hinge_sin;
  const SM_REAL v = (c.v - cpair->j * w) * cpair->inv_h;
  const SM_REAL u = (-c.u - cpair->g * v - cpair->i * w) * cpair->inv_d;
  /* The exit normal n = (x, y, z) + alpha N (Cartesian in the frame of h) in the neighbour's
   * terms: the hinge turns the plane of m = -e_z and N into that of m' and N' = cos N - sin' m
   * (sin' = N.m' = hinge_sin k'), so n.m' = -z cos + alpha sin' and n.N' = alpha cos + z sin';
   * the in-face part goes as a direction does in the passage, and |n| is unchanged. */
  if ((carry >> face) & 1) {
    const SM_REAL wn = -k_cos * tn.w + alpha * hinge_sin;
    const SM_REAL vn = (cn.v - cpair->j * wn) * cpair->inv_h;
    const SM_REAL un = (-cn.u - cpair->g * vn - cpair->i * wn) * cpair->inv_d;
    ray->normal_t = sm_vec(un, vn, wn);
    ray->normal_c = sm_vec(-cn.u, cn.v, cpair->k * wn);
    ray->normal_alpha = alpha * hinge_cos + cn.w * hinge_sin * cpair->k;
  } else {
    ray->normal_alpha = (SM_REAL)0;
  }
  /* The tangent's component along the neighbour's facet normal N', as the normal's above:
   * normal_part cos + z sin' (z the Cartesian out-of-face part). Unturned tets carry it across
   * (sm_ray's out_of_plane); the flat unfolding below keeps none. A ray
   * that meets the face almost tangentially can be turned back across it by the projection (its
   * normal part outweighs its tiny out-of-face part). The face is then crossed as the flat walk
   * crosses it, unfolded, which keeps the ray going. */
  ray->out_of_plane =
      w > (SM_REAL)0 ? normal_part * hinge_cos + c.w * hinge_sin * cpair->k : (SM_REAL)0;
  sm_vec3 entry = w > (SM_REAL)0 ? sm_vec(u, v, w) : sm_direction_passage(crossed, cpair, d);
  /* An unturned tet's direction need not point out of the face its motion leaves by, so
   * unfolded it can point back out of the neighbour (seen on rays that graze the horizon). The
   * ray then goes on along its motion unfolded, the way it was moving, instead of ending
   * degenerate. */
  if (!exit_normal && !(entry.w > (SM_REAL)0))
    entry = sm_direction_passage(crossed, cpair, sm_direction_to_exit(exit_face, motion));
  sm_step_enter(ray, next_base, p, entry);
}

/* The barycentric direction (slot `slot`) along which an unturned tet's ray with in-tet
 * direction d and out-of-plane part sigma moves: the chart direction of S = D + sigma N, from
 * the tet's rows position[4 j + i] (the weight change at local vertex j of the chart direction of
 * vertex i's R^4 position) and facet_j (that of N). */
SM_FUNC sm_vec3 sm_unturned_motion_of(const SM_GLOBAL SM_REAL* position, SM_REAL facet_0,
                                      SM_REAL facet_1, SM_REAL facet_2, SM_REAL facet_3,
                                      SM_INT slot, sm_vec3 d, SM_REAL sigma) {
  SM_REAL weight[4];
  weight[sm_slot_vertices[4 * slot + 0]] = -(d.u + d.v + d.w);
  weight[sm_slot_vertices[4 * slot + 1]] = d.u;
  weight[sm_slot_vertices[4 * slot + 2]] = d.v;
  weight[sm_slot_vertices[4 * slot + 3]] = d.w;
  const SM_REAL facet[4] = {facet_0, facet_1, facet_2, facet_3};
  SM_REAL m[4];
  for (SM_INT j = 0; j < 4; ++j) {
    m[j] = sigma * facet[j];
    for (SM_INT i = 0; i < 4; ++i) m[j] += position[4 * j + i] * weight[i];
  }
  return sm_vec(m[sm_slot_vertices[4 * slot + 1]], m[sm_slot_vertices[4 * slot + 2]],
                m[sm_slot_vertices[4 * slot + 3]]);
}

/* sm_unturned_motion_of for an unturned tet of the linear records (N's row in normal[1..3]). */
SM_FUNC sm_vec3 sm_unturned_motion(const SM_GLOBAL sm_tet_smooth* s, SM_INT slot, sm_vec3 d,
                                   SM_REAL sigma) {
  return sm_unturned_motion_of(s->tangent, -(s->normal[1] + s->normal[2] + s->normal[3]),
                               s->normal[1], s->normal[2], s->normal[3], slot, d, sigma);
}

/* The direction a smooth step from `ray` (records s) moves its position along: the ray's own, or
 * in an unturned tet sm_unturned_motion's. */
SM_FUNC sm_vec3 sm_smooth_motion(const SM_GLOBAL sm_tet_smooth* s, const sm_ray* ray) {
  if (!(s->normal[0] < (SM_REAL)0)) return ray->dir;
  return sm_unturned_motion(s, ray->base % 12, ray->dir, ray->out_of_plane);
}

/* The step through an unturned tet (apart from the smooth steps so that their path stays as
 * short as it was), of either field's records (their hinges): the position moves along `motion`
 * (sm_unturned_motion_of's), the direction and the out-of-plane part stay what they came in as,
 * and the ray crosses through the hinge or else unfolded. The tet has no field: a normal a smooth
 * neighbour carried in is not its own, and none goes out. */
SM_FUNC void sm_walk_step_unturned(const SM_GLOBAL sm_base* bases,
                                   const SM_GLOBAL SM_INT* face_boundary,
                                   const SM_GLOBAL SM_REAL* hinge_cos,
                                   const SM_GLOBAL SM_REAL* hinge_sin, sm_vec3 motion,
                                   sm_ray* ray) {
  ray->steps += 1;
  ray->normal_alpha = (SM_REAL)0;
  SM_REAL t;
  const SM_INT exit_face = sm_select_exit(ray->pos, motion, &t);
  if (exit_face < 0 || !SM_ISFINITE(t)) {
    ray->status = SM_STATUS_DEGENERATE;
    return;
  }
  const SM_GLOBAL sm_base* b = &bases[ray->base];
  /* |S| = |D + sigma N|, the length per unit of t along the motion. */
  SM_REAL speed = sm_cartesian_norm(b, ray->dir);
  speed = SM_SQRT(speed * speed + ray->out_of_plane * ray->out_of_plane);
  if (ray->max_length > (SM_REAL)0) {
    const sm_vec3 d = ray->dir;
    ray->dir = motion;
    const SM_INT stopped = sm_stop_at_length_speed(ray, t, speed);
    ray->dir = d;
    if (stopped) return;
  }
  ray->length += t * speed;
  const sm_vec3 p =
      sm_vec(ray->pos.u + t * motion.u, ray->pos.v + t * motion.v, ray->pos.w + t * motion.w);
  sm_smooth_step_exit(bases, face_boundary, hinge_cos, hinge_sin, 0, 0, exit_face, p, ray->dir,
                      ray->out_of_plane, motion, ray);
}

/* One step of the smooth model: walk.h's sm_walk_step, with the direction turned from the entry
 * to the exit normal and, at the passage, projected onto the neighbour's 3-plane through the
 * hinge. A tet marked flat takes walk.h's step unchanged, one marked unturned
 * sm_walk_step_unturned. The exit normal goes on in the ray as
 * the next step's entry normal, through the same hinge (or in the exit base, for a ray that
 * stays in its tet). */
SM_FUNC void sm_walk_step_smooth(const SM_GLOBAL sm_base* bases,
                                 const SM_GLOBAL sm_tet_smooth* smooth,
                                 const SM_GLOBAL SM_INT* face_boundary, sm_ray* ray, SM_INT model) {
  SM_CHECK_INDEX(ray->base, ray->base_count, "base");
  const SM_INT slot = ray->base % 12;
  const SM_INT tet = ray->base / 12;
  const SM_GLOBAL sm_tet_smooth* s = &smooth[tet];
  if (!(s->normal[0] > (SM_REAL)0)) {
    if (s->normal[0] < (SM_REAL)0) {
      sm_walk_step_unturned(bases, face_boundary, s->hinge_cos, s->hinge_sin,
                            sm_unturned_motion(s, slot, ray->dir, ray->out_of_plane), ray);
      return;
    }
    ray->out_of_plane = (SM_REAL)0; /* the flat passage unfolds the in-tet direction alone */
    ray->normal_alpha = (SM_REAL)0; /* the next smooth tet interpolates its entry normal */
    sm_walk_step(bases, face_boundary, ray);
    return;
  }
  const SM_GLOBAL sm_base* b = &bases[ray->base];
  sm_vec3 cd, p;
  const SM_INT exit_face = sm_smooth_step_to_exit(b, ray, &cd, &p);
  if (exit_face < 0) return;
  const sm_normal na = sm_entry_normal(b, s, slot, ray);
  const sm_normal nb = sm_normal_at(b, s, slot, p);
  SM_REAL normal_part;
  const sm_vec3 d = sm_smooth_turn_cartesian(&na, &nb, ray->dir, cd, model, &normal_part);
  sm_smooth_step_exit(bases, face_boundary, s->hinge_cos, s->hinge_sin, s->carry, &nb, exit_face, p,
                      d, normal_part, d, ray);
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
