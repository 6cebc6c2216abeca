/* The flat walk on the bases records with W rays in structure-of-arrays form (issue 17, "SIMD on
 * the CPU walker"): C++ only (GCC/Clang vector extensions), for the host. Included after walk.h
 * inside the namespace of one of its instances (walk_lanes_host.h at the project's flags; the
 * CPU walker's target objects, tracer/src/simd_walk.cpp), with the same SM_REAL, so it has no
 * include guard.
 *
 * Each step runs every lane through the same straight-line code in phases: gather the current
 * frames, select the exits and move to them (the barycentric arithmetic and the exit selection,
 * in W-wide vectors), gather the crossed and the neighbour's frames, then pass (in vectors).
 * Every operation is sm_walk_step's, in its order, and the lanes only choose between results
 * with masks, so each ray's hit is the scalar walk's bit for bit (no contraction into fused
 * multiply-adds: the host build does not contract, and the target objects are built with
 * -ffp-contract=off). W pays only where it is the register width in reals (AVX2: 4 doubles,
 * AVX-512: 8); wider vectors are split into pieces and lose (docs/performance.md).
 *
 * What the straight-line step does not do (a failed selection, the length bound inside the tet,
 * a boundary exit: once per ray at most, bar the rare degenerate ray) leaves the lane's state
 * untouched, and that lane then takes sm_walk_step itself. A lane whose ray ends takes the next
 * ray of the queue, so the group stays full until the queue is empty; the last rays then finish
 * one by one with sm_walk_step. */

/* The lane state of a group of W rays (what sm_ray holds for a flat walk). */
template <int W>
struct sm_lane_group {
  SM_REAL pu[W], pv[W], pw[W];
  SM_REAL du[W], dv[W], dw[W];
  SM_REAL length[W], max_length[W];
  SM_INT base[W], crossings[W], steps[W], status[W];
  SM_INT ray[W]; /* index of the lane's ray in the queue */
};

template <int W>
SM_FUNC void sm_lane_store(sm_lane_group<W>* g, int l, const sm_ray* r, SM_INT index) {
  g->pu[l] = r->pos.u;
  g->pv[l] = r->pos.v;
  g->pw[l] = r->pos.w;
  g->du[l] = r->dir.u;
  g->dv[l] = r->dir.v;
  g->dw[l] = r->dir.w;
  g->length[l] = r->length;
  g->max_length[l] = r->max_length;
  g->base[l] = r->base;
  g->crossings[l] = r->crossings;
  g->steps[l] = r->steps;
  g->status[l] = r->status;
  g->ray[l] = index;
}

/* The lane as an sm_ray of a flat walk (boundary -1: a lane holds running rays only). */
template <int W>
SM_FUNC sm_ray sm_lane_load(const sm_lane_group<W>* g, int l, SM_INT base_count) {
  sm_ray r;
  r.pos = sm_vec(g->pu[l], g->pv[l], g->pw[l]);
  r.dir = sm_vec(g->du[l], g->dv[l], g->dw[l]);
  r.length = g->length[l];
  r.max_length = g->max_length[l];
  r.base = g->base[l];
  r.status = g->status[l];
  r.crossings = g->crossings[l];
  r.boundary = -1;
  r.steps = g->steps[l];
  r.base_count = base_count;
  r.normal_t = sm_vec((SM_REAL)0, (SM_REAL)0, (SM_REAL)0);
  r.normal_c = r.normal_t;
  r.normal_alpha = (SM_REAL)0;
  r.normal_inv = (SM_REAL)0;
  r.out_of_plane = (SM_REAL)0;
  return r;
}

/* W lanes of reals as one GCC/Clang vector (lowered to whatever the target has: SSE2 pairs at
 * the project's flags, AVX2 or AVX-512 registers in the CPU walker's target objects), and the
 * integer vector of the same element width that its comparisons give (-1 true, 0 false). Plain
 * loops over the lanes were tried first: GCC 12 vectorised the gathers and, with
 * -fno-trapping-math, the passage, but never the selection (it carries "no face yet" as a boolean
 * of another width than the reals' masks, which it cannot convert), so the arithmetic is written in
 * vectors. */
template <int W>
struct sm_lanes;
#define SM_LANES_TYPES(LANES)                                                        \
  template <>                                                                        \
  struct sm_lanes<LANES> {                                                           \
    typedef SM_REAL real __attribute__((vector_size(LANES * sizeof(SM_REAL))));      \
    typedef std::conditional_t<sizeof(SM_REAL) == 8, int64_t, int32_t> mask_element; \
    typedef mask_element mask __attribute__((vector_size(LANES * sizeof(SM_REAL)))); \
  };
SM_LANES_TYPES(2)
SM_LANES_TYPES(4)
SM_LANES_TYPES(8)
#undef SM_LANES_TYPES

/* One step of sm_select_exit's loop for face `code` in every lane: taken if its weight
 * decreases and, compared by cross-multiplication, it is met before the best so far (best < 0:
 * none yet). Vectors go by pointer: by value they would change the calling convention with the
 * target (GCC's -Wpsabi), although every call is inlined. */
template <typename Real>
SM_FUNC void sm_lanes_candidate(const Real* weight, const Real* rate, SM_REAL code, Real* best,
                                Real* best_weight, Real* best_rate) {
  const Real zero = {};
  const Real w = *weight > zero ? *weight : zero;
  const auto take = (*rate < zero) & ((*best < zero) | (w * *best_rate > *best_weight * *rate));
  *best = take ? zero + code : *best;
  *best_weight = take ? w : *best_weight;
  *best_rate = take ? *rate : *best_rate;
}

/* One straight-line flat step of all W lanes (each running). A lane it cannot finish has
 * special[l] set and its state left as it was. */
template <int W>
SM_FUNC void sm_lanes_step(const sm_base* bases, SM_INT base_count, sm_lane_group<W>* g,
                           SM_INT* special) {
  typedef typename sm_lanes<W>::real real;
  typedef typename sm_lanes<W>::mask mask;
  const real zero = {};
  const real one = zero + (SM_REAL)1;
  /* Not std::numeric_limits: an unoptimised build would emit its inline max() in each SIMD
   * target's object, with that target's instructions (simd_walk.cpp). */
  const SM_REAL huge = sizeof(SM_REAL) == sizeof(double) ? (SM_REAL)DBL_MAX : (SM_REAL)FLT_MAX;
  /* Finite (as SM_ISFINITE: no infinity, no NaN) in every lane. */
#define SM_LANES_FINITE(x) (((x) <= zero + huge) & ((x) >= zero - huge))
#define SM_LANES_LOAD(name, array) \
  real name;                       \
  std::memcpy(&name, array, sizeof name)
  /* Phase 1: the current frames (a gather: one load per lane and field). */
  SM_REAL fd[W], fg[W], fh[W], fi[W], fj[W], fk[W];
  for (int l = 0; l < W; ++l) {
    SM_CHECK_INDEX(g->base[l], base_count, "base");
    const sm_base* b = &bases[g->base[l]];
    fd[l] = b->d;
    fg[l] = b->g;
    fh[l] = b->h;
    fi[l] = b->i;
    fj[l] = b->j;
    fk[l] = b->k;
  }
  /* Phase 2: sm_select_exit, the length, sm_step_to_exit's move, frame turns and clamp, every
   * value computed in every lane and chosen by masks. */
  SM_LANES_LOAD(u, g->pu);
  SM_LANES_LOAD(v, g->pv);
  SM_LANES_LOAD(w, g->pw);
  SM_LANES_LOAD(du, g->du);
  SM_LANES_LOAD(dv, g->dv);
  SM_LANES_LOAD(dw, g->dw);
  real best = zero - (SM_REAL)1, best_weight = zero, best_rate = zero;
  const real rest_weight = one - u - v - w, rest_rate = -(du + dv + dw);
  sm_lanes_candidate(&w, &dw, (SM_REAL)SM_EXIT_BASE, &best, &best_weight, &best_rate);
  sm_lanes_candidate(&v, &dv, (SM_REAL)SM_EXIT_PAIR, &best, &best_weight, &best_rate);
  sm_lanes_candidate(&u, &du, (SM_REAL)SM_EXIT_PREV_PAIR, &best, &best_weight, &best_rate);
  sm_lanes_candidate(&rest_weight, &rest_rate, (SM_REAL)SM_EXIT_NEXT_PAIR, &best, &best_weight,
                     &best_rate);
  const mask none = best < zero;
  const real t = none ? zero + (SM_REAL)SM_INFINITY : best_weight / -best_rate;
  /* sm_step_select's test: no exit, or a parameter that is not finite. */
  const mask no_exit = none | ~SM_LANES_FINITE(t);
  SM_LANES_LOAD(vd, fd);
  SM_LANES_LOAD(vg, fg);
  SM_LANES_LOAD(vh, fh);
  SM_LANES_LOAD(vi, fi);
  SM_LANES_LOAD(vj, fj);
  SM_LANES_LOAD(vk, fk);
  const real cx = vd * du + vg * dv + vi * dw;
  const real cy = vh * dv + vj * dw;
  const real cz = vk * dw;
  const real squares = cx * cx + cy * cy + cz * cz;
  real speed;
  for (int l = 0; l < W; ++l) speed[l] = SM_SQRT(squares[l]);
  /* sm_stop_at_length's test: the bound falls inside this tet. */
  SM_LANES_LOAD(length, g->length);
  SM_LANES_LOAD(max_length, g->max_length);
  const mask stops = (max_length > zero) & (t * speed >= max_length - length);
  const real new_length = length + t * speed;
  /* sm_step_to_exit: move, turn to prev or next, then to the pair unless the exit is the base
   * face. */
  const real qu = u + t * du, qv = v + t * dv, qw = w + t * dw;
  const real q_rest = one - qu - qv - qw;
  const real d_rest = -du - dv - dw;
  const mask to_prev = best == zero + (SM_REAL)SM_EXIT_PREV_PAIR;
  const mask to_next = best == zero + (SM_REAL)SM_EXIT_NEXT_PAIR;
  const real su = to_prev ? q_rest : to_next ? qv : qu;
  const real sv = to_prev ? qu : to_next ? q_rest : qv;
  const real sdu = to_prev ? d_rest : to_next ? dv : du;
  const real sdv = to_prev ? du : to_next ? d_rest : dv;
  const mask to_pair = best != zero + (SM_REAL)SM_EXIT_BASE;
  const real ru = to_pair ? one - su - sv - qw : su;
  const real rv = to_pair ? qw : sv;
  const real edu = to_pair ? -sdu - sdv - dw : sdu;
  const real edv = to_pair ? dw : sdv;
  const real edw = to_pair ? sdv : dw;
  /* sm_clamp_to_face */
  real eu = ru > zero ? ru : zero;
  real ev = rv > zero ? rv : zero;
  const real sum = eu + ev;
  const mask over = sum > one;
  eu = over ? eu / sum : eu;
  ev = over ? ev / sum : ev;
  /* The base of the exit face (integer table look-ups, per lane). */
  SM_INT exit_base[W];
  for (int l = 0; l < W; ++l) {
    const SM_INT face = best[l] < (SM_REAL)0 ? 0 : (SM_INT)best[l];
    const SM_INT slot = g->base[l] % 12;
    exit_base[l] = g->base[l] - slot + sm_exit_slot[4 * slot + face];
  }
  /* Phase 3: the crossed frame and the neighbour's (the crossed one again on the boundary, so
   * that every lane reads a record; its result is not used there). */
  SM_REAL xd[W], xg[W], xh[W], xi[W], xj[W], xk_ratio[W];
  SM_REAL ng[W], ni[W], nj[W], ninv_h[W], ninv_d[W];
  SM_INT next_base[W];
  for (int l = 0; l < W; ++l) {
    const sm_base* x = &bases[exit_base[l]];
    next_base[l] = x->cpair;
    xd[l] = x->d;
    xg[l] = x->g;
    xh[l] = x->h;
    xi[l] = x->i;
    xj[l] = x->j;
    xk_ratio[l] = x->k_ratio;
    SM_CHECK_INDEX(x->cpair < 0 ? exit_base[l] : x->cpair, base_count, "cpair");
    const sm_base* n = &bases[x->cpair < 0 ? exit_base[l] : x->cpair];
    ng[l] = n->g;
    ni[l] = n->i;
    nj[l] = n->j;
    ninv_h[l] = n->inv_h;
    ninv_d[l] = n->inv_d;
  }
  /* Phase 4: sm_direction_passage and sm_step_enter, committed where the lane could pass. */
  SM_LANES_LOAD(vxd, xd);
  SM_LANES_LOAD(vxg, xg);
  SM_LANES_LOAD(vxh, xh);
  SM_LANES_LOAD(vxi, xi);
  SM_LANES_LOAD(vxj, xj);
  SM_LANES_LOAD(vxk_ratio, xk_ratio);
  SM_LANES_LOAD(vng, ng);
  SM_LANES_LOAD(vni, ni);
  SM_LANES_LOAD(vnj, nj);
  SM_LANES_LOAD(vninv_h, ninv_h);
  SM_LANES_LOAD(vninv_d, ninv_d);
  const real pcx = vxd * edu + vxg * edv + vxi * edw;
  const real pcy = vxh * edv + vxj * edw;
  const real nw = -vxk_ratio * edw;
  const real nv = (pcy - vnj * nw) * vninv_h;
  const real nu = (-pcx - vng * nv - vni * nw) * vninv_d;
  real next_real;
  for (int l = 0; l < W; ++l) next_real[l] = (SM_REAL)next_base[l];
  const mask skip = no_exit | stops | (next_real < zero);
  const mask degenerate = ~(nw > zero) | ~SM_LANES_FINITE(nu) | ~SM_LANES_FINITE(nv);
  const real entry_u = one - eu - ev;
  const real new_u = skip ? u : entry_u, new_v = skip ? v : ev, new_w = skip ? w : zero;
  const real new_du = skip ? du : nu, new_dv = skip ? dv : nv, new_dw = skip ? dw : nw;
  const real kept_length = skip ? length : new_length;
  std::memcpy(g->pu, &new_u, sizeof new_u);
  std::memcpy(g->pv, &new_v, sizeof new_v);
  std::memcpy(g->pw, &new_w, sizeof new_w);
  std::memcpy(g->du, &new_du, sizeof new_du);
  std::memcpy(g->dv, &new_dv, sizeof new_dv);
  std::memcpy(g->dw, &new_dw, sizeof new_dw);
  std::memcpy(g->length, &kept_length, sizeof kept_length);
#undef SM_LANES_LOAD
#undef SM_LANES_FINITE
  for (int l = 0; l < W; ++l) {
    const bool lane_skip = skip[l] != 0;
    special[l] = lane_skip;
    g->base[l] = lane_skip ? g->base[l] : next_base[l];
    g->crossings[l] += lane_skip ? 0 : 1;
    g->steps[l] += lane_skip ? 0 : 1;
    g->status[l] = lane_skip || !degenerate[l] ? g->status[l] : SM_STATUS_DEGENERATE;
  }
}

/* Walks starts[0..count) into hits[0..count) with W rays per lane group: the hits of
 * sm_walk_ray(bases, face_boundary, base_count, starts[n], max_steps), bit for bit. */
template <int W>
SM_FUNC void sm_walk_rays_lanes(const sm_base* bases, const SM_INT* face_boundary,
                                SM_INT base_count, const sm_ray_start* starts, sm_ray_hit* hits,
                                SM_INT count, SM_INT max_steps) {
  sm_lane_group<W> g;
  SM_INT next = 0;
  /* Puts the next ray that does not end at its start into lane l; 0 when the queue is empty. */
  auto refill = [&](int l) -> int {
    while (next < count) {
      const SM_INT n = next++;
      sm_ray r;
      sm_ray_init(&r, starts[n], base_count);
      if (sm_walk_continues(&r, max_steps)) {
        sm_lane_store(&g, l, &r, n);
        return 1;
      }
      hits[n] = sm_ray_result(&r);
    }
    return 0;
  };
  int live = 0;
  while (live < W && refill(live)) ++live;
  if (live == W) {
    SM_INT special[W];
    for (;;) {
      sm_lanes_step<W>(bases, base_count, &g, special);
      bool full = true;
      for (int l = 0; l < W; ++l) {
        if (!special[l] && g.status[l] == SM_STATUS_RUNNING && g.steps[l] < max_steps) continue;
        sm_ray r = sm_lane_load(&g, l, base_count);
        if (special[l]) sm_walk_step(bases, face_boundary, &r);
        if (sm_walk_continues(&r, max_steps)) {
          sm_lane_store(&g, l, &r, g.ray[l]);
          continue;
        }
        hits[g.ray[l]] = sm_ray_result(&r);
        if (!refill(l)) {
          g.status[l] = -1; /* empty: the queue has run dry */
          full = false;
        }
      }
      /* The group is no longer full: its other lanes finish one by one below. */
      if (!full) break;
    }
  }
  /* The lanes still walking (fewer than W rays were left), one ray at a time. */
  for (int l = 0; l < live; ++l) {
    if (g.status[l] < 0) continue;
    sm_ray r = sm_lane_load(&g, l, base_count);
    while (sm_walk_continues(&r, max_steps)) sm_walk_step(bases, face_boundary, &r);
    hits[g.ray[l]] = sm_ray_result(&r);
  }
}
