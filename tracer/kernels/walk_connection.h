/* The interpolated-connection geodesic model (docs/tracer.md, "Interpolated connection"): the
 * geodesic equation x'' = -Gamma(x)(x', x') integrated in the mesh's chart, with the metric g_ij
 * and the Christoffel symbols Gamma^k_ij given at the tet's four corners and interpolated
 * barycentrically. Intrinsic: it needs a chart and a metric, no embedding. Included after
 * walk_smooth.h (for sm_slot_vertices), in the same C subset and with the same SM_REAL; no include
 * guard for the same reason.
 *
 * The ray's state stays walk.h's (a base, a barycentric position and direction in it); a step
 * turns it into chart position x and chart velocity v through the tet's chart corners, normalises
 * |v|_g = 1 in the interpolated metric (so the parameter is arclength), and takes RK4 steps whose
 * size is 1.25 times the straight chart line's exit parameter. When a step ends outside the tet,
 * the exit is where the first barycentric weight reaches 0 along the step's cubic Hermite dense
 * output (a safeguarded Newton root per face), and one more RK4 step from the step's start to
 * that parameter gives the exit state, put exactly on the face. Across an interior face the chart
 * velocity carries over in the chart: written on the face's two edge vectors and their cross
 * product in this tet, it is rebuilt on the same three vectors of the neighbour's chart corners,
 * which also maps it through a gluing (a translation or turn of the chart: an orientation
 * preserving isometry of the chart keeps the cross product). */

typedef struct {
  SM_REAL corner[12];                /* chart positions of local vertices 0..3 */
  SM_REAL inverse[9];                /* E^-1, E = (X1-X0, X2-X0, X3-X0) as columns, row major */
  SM_REAL metric[24];                /* per corner: g11 g12 g13 g22 g23 g33 */
  SM_REAL christoffel[72];           /* per corner, per k: Gamma^k_11 _12 _13 _22 _23 _33 */
  SM_REAL gradient[72];              /* per corner, per m: d_m g11 ... d_m g33 */
  SM_REAL christoffel_gradient[216]; /* per corner, per m: d_m of the 18 Christoffel values */
} sm_tet_connection;

/* The model code (beside walk_smooth.h's and walk_smooth_quadratic.h's). */
#define SM_GEODESIC_CONNECTION 4

/* RK4 steps tried inside one tet before the step hands the ray back (it goes on in the same tet
 * at the next step; only a ray that the connection bends back from every face needs more). */
#define SM_CONNECTION_SUBSTEPS 8

/* The four barycentric weights of chart point x. */
SM_FUNC void sm_connection_weights(const SM_GLOBAL sm_tet_connection* c, const SM_REAL* x,
                                   SM_REAL* l) {
  const SM_REAL r0 = x[0] - c->corner[0], r1 = x[1] - c->corner[1], r2 = x[2] - c->corner[2];
  l[1] = c->inverse[0] * r0 + c->inverse[1] * r1 + c->inverse[2] * r2;
  l[2] = c->inverse[3] * r0 + c->inverse[4] * r1 + c->inverse[5] * r2;
  l[3] = c->inverse[6] * r0 + c->inverse[7] * r1 + c->inverse[8] * r2;
  l[0] = (SM_REAL)1 - l[1] - l[2] - l[3];
}

/* The weight rates of chart velocity v (they sum to 0). */
SM_FUNC void sm_connection_rates(const SM_GLOBAL sm_tet_connection* c, const SM_REAL* v,
                                 SM_REAL* dl) {
  dl[1] = c->inverse[0] * v[0] + c->inverse[1] * v[1] + c->inverse[2] * v[2];
  dl[2] = c->inverse[3] * v[0] + c->inverse[4] * v[1] + c->inverse[5] * v[2];
  dl[3] = c->inverse[6] * v[0] + c->inverse[7] * v[1] + c->inverse[8] * v[2];
  dl[0] = -dl[1] - dl[2] - dl[3];
}

/* The products v_i v_j in the symmetric order 11 12 13 22 23 33, the off-diagonal ones doubled
 * (each stands for ij and ji). */
SM_FUNC void sm_connection_products(const SM_REAL* v, SM_REAL* vv) {
  vv[0] = v[0] * v[0];
  vv[1] = (SM_REAL)2 * v[0] * v[1];
  vv[2] = (SM_REAL)2 * v[0] * v[2];
  vv[3] = v[1] * v[1];
  vv[4] = (SM_REAL)2 * v[1] * v[2];
  vv[5] = v[2] * v[2];
}

/* The acceleration a^k = -Gamma^k_ij(x) v^i v^j, with Gamma at x the halved Taylor blend that
 * sm_connection_normalise explains: sum_q l_q (Gamma_q + 1/2 dGamma_q (x - X_q)), third-order
 * accurate where linear interpolation is second-order (it matters where a tet spans a large part
 * of the scale on which Gamma changes, as at the Ellis throat). */
SM_FUNC void sm_connection_acceleration(const SM_GLOBAL sm_tet_connection* c, const SM_REAL* x,
                                        const SM_REAL* v, SM_REAL* a) {
  SM_REAL l[4], vv[6], gamma[18];
  sm_connection_weights(c, x, l);
  sm_connection_products(v, vv);
  for (SM_INT s = 0; s < 18; ++s) gamma[s] = (SM_REAL)0;
  for (SM_INT q = 0; q < 4; ++q) {
    const SM_GLOBAL SM_REAL* g = &c->christoffel[18 * q];
    const SM_GLOBAL SM_REAL* dg = &c->christoffel_gradient[54 * q];
    const SM_REAL r0 = (SM_REAL)0.5 * (x[0] - c->corner[3 * q]);
    const SM_REAL r1 = (SM_REAL)0.5 * (x[1] - c->corner[3 * q + 1]);
    const SM_REAL r2 = (SM_REAL)0.5 * (x[2] - c->corner[3 * q + 2]);
    for (SM_INT s = 0; s < 18; ++s)
      gamma[s] += l[q] * (g[s] + r0 * dg[s] + r1 * dg[18 + s] + r2 * dg[36 + s]);
  }
  for (SM_INT k = 0; k < 3; ++k) {
    const SM_REAL* gk = &gamma[6 * k];
    a[k] = -(gk[0] * vv[0] + gk[1] * vv[1] + gk[2] * vv[2] + gk[3] * vv[3] + gk[4] * vv[4] +
             gk[5] * vv[5]);
  }
}

/* v scaled to unit length in the metric at chart point x (weights l), unchanged if that length
 * is not positive and finite. The metric there is the blend sum_q l_q (g_q + 1/2 dg_q (x - X_q))
 * of the corners' first-order Taylor expansions, halved: linear interpolation errs by
 * -1/2 sum_q l_q H(X_q - x, X_q - x) and the full Taylor blend by +1/2 of the same, so their mean
 * is third-order accurate where linear interpolation is second-order. The arclength that the
 * normalisation fixes is then right to O(h^3) per tet, not O(h^2) (which, with the metric's
 * steep growth toward the hyperbolic ball's rim or the Ellis throat, dominated the error). */
SM_FUNC void sm_connection_normalise(const SM_GLOBAL sm_tet_connection* c, const SM_REAL* x,
                                     const SM_REAL* l, SM_REAL* v) {
  SM_REAL vv[6];
  sm_connection_products(v, vv);
  SM_REAL norm2 = (SM_REAL)0;
  for (SM_INT q = 0; q < 4; ++q) {
    const SM_GLOBAL SM_REAL* g = &c->metric[6 * q];
    const SM_GLOBAL SM_REAL* dg = &c->gradient[18 * q];
    const SM_REAL r0 = (SM_REAL)0.5 * (x[0] - c->corner[3 * q]);
    const SM_REAL r1 = (SM_REAL)0.5 * (x[1] - c->corner[3 * q + 1]);
    const SM_REAL r2 = (SM_REAL)0.5 * (x[2] - c->corner[3 * q + 2]);
    SM_REAL sum = (SM_REAL)0;
    for (SM_INT s = 0; s < 6; ++s)
      sum += (g[s] + r0 * dg[s] + r1 * dg[6 + s] + r2 * dg[12 + s]) * vv[s];
    norm2 += l[q] * sum;
  }
  if (!(norm2 > (SM_REAL)0) || !SM_ISFINITE(norm2)) return;
  const SM_REAL inv = (SM_REAL)1 / SM_SQRT(norm2);
  v[0] *= inv;
  v[1] *= inv;
  v[2] *= inv;
}

/* One classical RK4 step of size s of (x, v) -> (x1, v1). */
SM_FUNC void sm_connection_rk4(const SM_GLOBAL sm_tet_connection* c, const SM_REAL* x,
                               const SM_REAL* v, SM_REAL s, SM_REAL* x1, SM_REAL* v1) {
  SM_REAL a1[3], a2[3], a3[3], a4[3], xs[3], vs2[3], vs3[3], vs4[3];
  const SM_REAL half_step = (SM_REAL)0.5 * s;
  sm_connection_acceleration(c, x, v, a1);
  for (SM_INT i = 0; i < 3; ++i) {
    xs[i] = x[i] + half_step * v[i];
    vs2[i] = v[i] + half_step * a1[i];
  }
  sm_connection_acceleration(c, xs, vs2, a2);
  for (SM_INT i = 0; i < 3; ++i) {
    xs[i] = x[i] + half_step * vs2[i];
    vs3[i] = v[i] + half_step * a2[i];
  }
  sm_connection_acceleration(c, xs, vs3, a3);
  for (SM_INT i = 0; i < 3; ++i) {
    xs[i] = x[i] + s * vs3[i];
    vs4[i] = v[i] + s * a3[i];
  }
  sm_connection_acceleration(c, xs, vs4, a4);
  const SM_REAL sixth = s / (SM_REAL)6;
  for (SM_INT i = 0; i < 3; ++i) {
    x1[i] = x[i] + sixth * (v[i] + (SM_REAL)2 * vs2[i] + (SM_REAL)2 * vs3[i] + vs4[i]);
    v1[i] = v[i] + sixth * (a1[i] + (SM_REAL)2 * a2[i] + (SM_REAL)2 * a3[i] + a4[i]);
  }
}

/* The cubic Hermite f(tau) on [0, 1] with f(0) = f0, f'(0) = m0, f(1) = f1, f'(1) = m1, and its
 * derivative. */
SM_FUNC SM_REAL sm_hermite(SM_REAL f0, SM_REAL m0, SM_REAL f1, SM_REAL m1, SM_REAL tau,
                           SM_REAL* slope) {
  const SM_REAL t2 = tau * tau, t3 = t2 * tau;
  *slope = f0 * ((SM_REAL)6 * t2 - (SM_REAL)6 * tau) +
           m0 * ((SM_REAL)3 * t2 - (SM_REAL)4 * tau + 1) +
           f1 * ((SM_REAL)6 * tau - (SM_REAL)6 * t2) + m1 * ((SM_REAL)3 * t2 - (SM_REAL)2 * tau);
  return f0 * ((SM_REAL)2 * t3 - (SM_REAL)3 * t2 + 1) + m0 * (t3 - (SM_REAL)2 * t2 + tau) +
         f1 * ((SM_REAL)3 * t2 - (SM_REAL)2 * t3) + m1 * (t3 - t2);
}

/* The first falling crossing in [0, 1] of the Hermite cubic with f0 >= 0 > f1: the first of 8
 * equal subintervals over which f goes from >= 0 to < 0 brackets it (so that a cubic which
 * dips below 0 and comes back is cut where it leaves, not on its rising side, where the ray would
 * cross the face inward), then Newton from the secant's root, kept inside the shrinking bracket
 * (bisection where Newton would leave it). A straight line (the flat metric) is solved exactly by
 * the first secant. */
SM_FUNC SM_REAL sm_hermite_root(SM_REAL f0, SM_REAL m0, SM_REAL f1, SM_REAL m1) {
  SM_REAL lo = (SM_REAL)0, hi = (SM_REAL)1, f_lo = f0, f_hi = f1, slope;
  for (SM_INT k = 1; k < 8; ++k) {
    const SM_REAL tk = (SM_REAL)k / (SM_REAL)8;
    const SM_REAL fk = sm_hermite(f0, m0, f1, m1, tk, &slope);
    if (fk < (SM_REAL)0) {
      hi = tk;
      f_hi = fk;
      break;
    }
    lo = tk;
    f_lo = fk;
  }
  SM_REAL tau = lo + (hi - lo) * f_lo / (f_lo - f_hi);
  for (SM_INT n = 0; n < 40; ++n) {
    const SM_REAL f = sm_hermite(f0, m0, f1, m1, tau, &slope);
    if (f == (SM_REAL)0) break;
    if (f > (SM_REAL)0)
      lo = tau;
    else
      hi = tau;
    SM_REAL next = slope != (SM_REAL)0 ? tau - f / slope : (SM_REAL)0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = (SM_REAL)0.5 * (lo + hi);
    if (next == tau) break;
    tau = next;
  }
  return tau;
}

/* Barycentric (position, direction) of slot `slot` from the four weights and rates. */
SM_FUNC sm_vec3 sm_connection_slot_triple(SM_INT slot, const SM_REAL* l) {
  return sm_vec(l[sm_slot_vertices[4 * slot + 1]], l[sm_slot_vertices[4 * slot + 2]],
                l[sm_slot_vertices[4 * slot + 3]]);
}

/* The chart point and chart velocity of a slot's barycentric position p and direction d. */
SM_FUNC void sm_connection_chart(const SM_GLOBAL sm_tet_connection* c, SM_INT slot, sm_vec3 p,
                                 sm_vec3 d, SM_REAL* x, SM_REAL* v) {
  SM_REAL l[4], dl[4];
  l[sm_slot_vertices[4 * slot + 0]] = (SM_REAL)1 - p.u - p.v - p.w;
  l[sm_slot_vertices[4 * slot + 1]] = p.u;
  l[sm_slot_vertices[4 * slot + 2]] = p.v;
  l[sm_slot_vertices[4 * slot + 3]] = p.w;
  dl[sm_slot_vertices[4 * slot + 0]] = -d.u - d.v - d.w;
  dl[sm_slot_vertices[4 * slot + 1]] = d.u;
  dl[sm_slot_vertices[4 * slot + 2]] = d.v;
  dl[sm_slot_vertices[4 * slot + 3]] = d.w;
  for (SM_INT i = 0; i < 3; ++i) {
    x[i] = (SM_REAL)0;
    v[i] = (SM_REAL)0;
    for (SM_INT q = 0; q < 4; ++q) {
      x[i] += l[q] * c->corner[3 * q + i];
      v[i] += dl[q] * c->corner[3 * q + i];
    }
  }
}

/* The chart velocity v, given on the face (A, B, C) of tet c (local vertices a, b, cc), as the
 * neighbour's chart velocity on its copy (A', B', C') of the face (local vertices a2, b2, c2 of
 * tet n): v = alpha (B-A) + beta (C-A) + gamma (B-A)x(C-A) -> the same combination of the primed
 * vectors. */
SM_FUNC void sm_connection_carry(const SM_GLOBAL sm_tet_connection* c, SM_INT a, SM_INT b,
                                 SM_INT cc, const SM_GLOBAL sm_tet_connection* n, SM_INT a2,
                                 SM_INT b2, SM_INT c2, const SM_REAL* v, SM_REAL* out) {
  SM_REAL e1[3], e2[3], f1[3], f2[3];
  for (SM_INT i = 0; i < 3; ++i) {
    e1[i] = c->corner[3 * b + i] - c->corner[3 * a + i];
    e2[i] = c->corner[3 * cc + i] - c->corner[3 * a + i];
    f1[i] = n->corner[3 * b2 + i] - n->corner[3 * a2 + i];
    f2[i] = n->corner[3 * c2 + i] - n->corner[3 * a2 + i];
  }
  const SM_REAL nn[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                         e1[0] * e2[1] - e1[1] * e2[0]};
  const SM_REAL mm[3] = {f1[1] * f2[2] - f1[2] * f2[1], f1[2] * f2[0] - f1[0] * f2[2],
                         f1[0] * f2[1] - f1[1] * f2[0]};
  const SM_REAL n2 = nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2];
  const SM_REAL gamma = (v[0] * nn[0] + v[1] * nn[1] + v[2] * nn[2]) / n2;
  /* The tangential part on (e1, e2) by its 2x2 Gram system. */
  const SM_REAL t[3] = {v[0] - gamma * nn[0], v[1] - gamma * nn[1], v[2] - gamma * nn[2]};
  const SM_REAL g11 = e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2];
  const SM_REAL g12 = e1[0] * e2[0] + e1[1] * e2[1] + e1[2] * e2[2];
  const SM_REAL g22 = e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2];
  const SM_REAL r1 = t[0] * e1[0] + t[1] * e1[1] + t[2] * e1[2];
  const SM_REAL r2 = t[0] * e2[0] + t[1] * e2[1] + t[2] * e2[2];
  const SM_REAL det = g11 * g22 - g12 * g12;
  const SM_REAL alpha = (g22 * r1 - g12 * r2) / det;
  const SM_REAL beta = (g11 * r2 - g12 * r1) / det;
  for (SM_INT i = 0; i < 3; ++i) out[i] = alpha * f1[i] + beta * f2[i] + gamma * mm[i];
}

/* One step in the connection model: integrate through the current tet to its exit face, then
 * stop on the boundary or pass into the neighbour. A ray with a length bound ends where its
 * arclength reaches it. */
SM_FUNC void sm_walk_step_connection(const SM_GLOBAL sm_base* bases,
                                     const SM_GLOBAL sm_tet_connection* connection,
                                     const SM_GLOBAL SM_INT* face_boundary, sm_ray* ray) {
  SM_CHECK_INDEX(ray->base, ray->base_count, "base");
  ray->steps += 1;
  const SM_INT slot = ray->base % 12;
  const SM_INT tet = ray->base / 12;
  const SM_GLOBAL sm_tet_connection* c = &connection[tet];
  SM_REAL x[3], v[3], l[4], dl[4];
  sm_connection_chart(c, slot, ray->pos, ray->dir, x, v);
  sm_connection_weights(c, x, l);
  sm_connection_normalise(c, x, l, v);
  const SM_INT bounded = ray->max_length > (SM_REAL)0;
  for (SM_INT sub = 0; sub < SM_CONNECTION_SUBSTEPS; ++sub) {
    sm_connection_rates(c, v, dl);
    /* The straight chart line's exit parameter, as sm_select_exit finds it. */
    SM_REAL s_line = SM_INFINITY;
    for (SM_INT q = 0; q < 4; ++q)
      if (dl[q] < (SM_REAL)0) {
        const SM_REAL w = l[q] > (SM_REAL)0 ? l[q] : (SM_REAL)0;
        const SM_REAL t = w / -dl[q];
        if (t < s_line) s_line = t;
      }
    if (!SM_ISFINITE(s_line)) {
      ray->status = SM_STATUS_DEGENERATE;
      return;
    }
    SM_REAL s = (SM_REAL)1.25 * s_line;
    const SM_REAL left = ray->max_length - ray->length;
    const SM_INT last = bounded && s >= left;
    if (last) s = left > (SM_REAL)0 ? left : (SM_REAL)0;
    SM_REAL x1[3], v1[3], l1[4], dl1[4];
    sm_connection_rk4(c, x, v, s, x1, v1);
    sm_connection_weights(c, x1, l1);
    /* The first face whose weight the step takes below 0, along the Hermite dense output. */
    SM_INT face = -1;
    SM_REAL tau = (SM_REAL)2;
    sm_connection_rates(c, v1, dl1);
    /* A weight that ends at exactly 0 still falling counts as crossed (else a ray that starts
     * on a face it is leaving, s = 0, would never move), at the step's end; one that starts at
     * or below 0 and falling is crossed at once; one that starts at 0 rising (the entry face)
     * is crossed where the cubic first falls below 0. */
    for (SM_INT q = 0; q < 4; ++q)
      if (l1[q] < (SM_REAL)0 || (l1[q] == (SM_REAL)0 && dl1[q] < (SM_REAL)0)) {
        const SM_REAL f0 = l[q] > (SM_REAL)0 ? l[q] : (SM_REAL)0;
        /* A weight rising at both ends of the step, or at 0 and rising where it would be crossed
         * at once, is below 0 by rounding only (the ray is on that face, or at an edge beside
         * the face it is leaving): crossing it would send the ray back through a face it is
         * entering, a degenerate step. */
        if (dl[q] > (SM_REAL)0 && dl1[q] > (SM_REAL)0) continue;
        const SM_REAL r = (f0 == (SM_REAL)0 && dl[q] < (SM_REAL)0) ? (SM_REAL)0
                          : !(l1[q] < (SM_REAL)0)
                              ? (SM_REAL)1
                              : sm_hermite_root(f0, s * dl[q], l1[q], s * dl1[q]);
        if (r == (SM_REAL)0 && !(dl[q] < (SM_REAL)0)) continue;
        if (r < tau) {
          tau = r;
          face = q;
        }
      }
    if (face < 0) {
      for (SM_INT i = 0; i < 3; ++i) {
        x[i] = x1[i];
        v[i] = v1[i];
      }
      for (SM_INT q = 0; q < 4; ++q) l[q] = l1[q];
      sm_connection_normalise(c, x, l, v);
      if (last) {
        ray->length = ray->max_length;
        ray->status = SM_STATUS_LENGTH;
        break;
      }
      ray->length += s;
      continue;
    }
    /* The exit state: one RK4 step from the step's start to the root, put on the face. */
    const SM_REAL s_exit = tau * s;
    sm_connection_rk4(c, x, v, s_exit, x1, v1);
    sm_connection_weights(c, x1, l1);
    l1[face] = (SM_REAL)0;
    SM_REAL sum = (SM_REAL)0;
    for (SM_INT q = 0; q < 4; ++q) {
      if (l1[q] < (SM_REAL)0) l1[q] = (SM_REAL)0;
      sum += l1[q];
    }
    for (SM_INT q = 0; q < 4; ++q) l1[q] /= sum;
    sm_connection_normalise(c, x1, l1, v1);
    ray->length += s_exit;
    sm_connection_rates(c, v1, dl1);
    ray->pos = sm_connection_slot_triple(slot, l1);
    ray->dir = sm_connection_slot_triple(slot, dl1);
    /* Which of the slot's weights reached 0 names walk.h's exit face. */
    const SM_INT exit_face = face == sm_slot_vertices[4 * slot + 3]   ? SM_EXIT_BASE
                             : face == sm_slot_vertices[4 * slot + 2] ? SM_EXIT_PAIR
                             : face == sm_slot_vertices[4 * slot + 1] ? SM_EXIT_PREV_PAIR
                                                                      : SM_EXIT_NEXT_PAIR;
    sm_vec3 p, d;
    const SM_INT h = sm_step_to_exit(ray, exit_face, (SM_REAL)0, &p, &d);
    const SM_INT next_base = bases[h].cpair;
    if (next_base < 0) {
      sm_step_boundary(face_boundary, ray, h, p, d);
      return;
    }
    SM_CHECK_INDEX(next_base, ray->base_count, "cpair");
    /* The face (a, b, c) of base h is (b', a', c') of next_base. */
    const SM_INT hs = h % 12, ns = next_base % 12;
    const SM_GLOBAL sm_tet_connection* n = &connection[next_base / 12];
    SM_REAL w[3], dn[4];
    sm_connection_carry(c, sm_slot_vertices[4 * hs + 0], sm_slot_vertices[4 * hs + 1],
                        sm_slot_vertices[4 * hs + 2], n, sm_slot_vertices[4 * ns + 1],
                        sm_slot_vertices[4 * ns + 0], sm_slot_vertices[4 * ns + 2], v1, w);
    sm_connection_rates(n, w, dn);
    sm_step_enter(ray, next_base, p, sm_connection_slot_triple(ns, dn));
    return;
  }
  /* Still inside (a bound reached, or the substeps spent): the state in the current slot. */
  sm_connection_rates(c, v, dl);
  ray->pos = sm_connection_slot_triple(slot, l);
  ray->dir = sm_connection_slot_triple(slot, dl);
}
