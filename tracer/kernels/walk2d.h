/* The 2D walk: door-in/door-out on triangles (dissertation §4.2), in the C subset that OpenCL C
 * and C++ share (walk_common.h). SM_REAL must be defined (float or double) before inclusion.
 *
 * Each triangle is laid out in its own plane frame, fixed by its three R^3 edge lengths (the
 * triangle's metric): vertex 0 at (0, 0), vertex 1 at (x1, 0), vertex 2 at (x2, y2), y2 > 0
 * (counter-clockwise, as in the chart). A ray is a point (barycentric weights) and a unit
 * direction in that frame. It runs straight to the edge it leaves by (door out); the
 * neighbour's frame holds the same edge with the same length, so the direction is unfolded
 * isometrically: its components along the edge and across it are kept (door in).
 *
 * No include guard, as walk.h: the host includes it once per precision, each in its own namespace
 * (walk2d_host.h); walk2d.cl includes it once. Both include walk_common.h (the macro layer) first:
 * the embedded kernel inlines only walk2d.cl's own includes, so this file includes nothing. */

/* One triangle: its frame and its edges. Edge e runs from vertex e to vertex (e + 1) % 3. */
typedef struct {
  SM_REAL x1, x2, y2;
  SM_INT neighbour[3];      /* triangle across edge e, or -1 on the boundary */
  SM_INT neighbour_edge[3]; /* which edge of that neighbour is the shared one */
  SM_INT boundary[3];       /* boundary id of edge e (when neighbour[e] < 0) */
} Sm2Triangle;

typedef struct {
  SM_INT triangle;
  SM_REAL b[3];   /* barycentric weights of the three vertices */
  SM_REAL dx, dy; /* unit direction in the triangle's frame */
  SM_REAL length; /* metric length travelled */
  SM_INT crossings;
  SM_INT status;      /* SM_STATUS_* */
  SM_INT boundary;    /* boundary id reached, or -1 */
  SM_REAL max_length; /* the walk ends where its length reaches this (SM_STATUS_LENGTH); <= 0:
                         no bound */
} Sm2Ray;

/* Vertex k of the triangle's frame. */
SM_FUNC void sm2_vertex(const Sm2Triangle* t, SM_INT k, SM_REAL* x, SM_REAL* y) {
  *x = k == 0 ? (SM_REAL)0 : (k == 1 ? t->x1 : t->x2);
  *y = k == 2 ? t->y2 : (SM_REAL)0;
}

/* Rates of change of the barycentric weights along the frame vector (dx, dy): the gradient of
 * weight k is the inward normal of the opposite edge over twice the area. */
SM_FUNC void sm2_barycentric_rates(const Sm2Triangle* t, SM_REAL dx, SM_REAL dy, SM_REAL* rate) {
  const SM_REAL twice_area = t->x1 * t->y2;
  SM_INT k;
  for (k = 0; k < 3; ++k) {
    SM_REAL ax, ay, bx, by;
    sm2_vertex(t, (k + 1) % 3, &ax, &ay);
    sm2_vertex(t, (k + 2) % 3, &bx, &by);
    /* Opposite edge a -> b; the vertex k lies on its left, so grad = (-(by-ay), bx-ax) / 2A. */
    rate[k] = (-(by - ay) * dx + (bx - ax) * dy) / twice_area;
  }
}

/* Door out: the weight that reaches 0 first along `rate`, with the distance to it in *distance.
 * Weight k vanishes on edge (k + 1) % 3. The edge the ray came in by has a weight of 0 that
 * grows, so it is never chosen again. Returns -1 when no weight falls. */
SM_FUNC SM_INT sm2_door_out(const Sm2Ray* ray, const SM_REAL* rate, SM_REAL* distance) {
  SM_INT exit_weight = -1;
  SM_REAL best = SM_INFINITY;
  SM_INT k;
  for (k = 0; k < 3; ++k) {
    if (rate[k] < 0) {
      const SM_REAL b = ray->b[k] > 0 ? ray->b[k] : (SM_REAL)0;
      const SM_REAL s = -b / rate[k];
      if (s < best) {
        best = s;
        exit_weight = k;
      }
    }
  }
  *distance = best;
  return exit_weight;
}

/* Moves the ray `distance` along `rate` onto the edge where weight `exit_weight` vanishes and
 * returns that edge. The point is kept on the edge exactly: the two weights left are clamped and
 * renormalised. */
SM_FUNC SM_INT sm2_move_to_edge(Sm2Ray* ray, const SM_REAL* rate, SM_REAL distance,
                                SM_INT exit_weight) {
  SM_INT k;
  for (k = 0; k < 3; ++k) ray->b[k] += distance * rate[k];
  ray->b[exit_weight] = 0;
  ray->length += distance;
  {
    const SM_INT edge = (exit_weight + 1) % 3;
    const SM_INT from = edge, to = (edge + 1) % 3;
    SM_REAL bf = ray->b[from] > 0 ? ray->b[from] : (SM_REAL)0;
    SM_REAL bt = ray->b[to] > 0 ? ray->b[to] : (SM_REAL)0;
    const SM_REAL sum = bf + bt;
    ray->b[from] = bf / sum;
    ray->b[to] = bt / sum;
    return edge;
  }
}

/* The unit vector (*ux, *uy) along the frame vector from vertex `from` to vertex `to`. */
SM_FUNC void sm2_unit_between(const Sm2Triangle* t, SM_INT from, SM_INT to, SM_REAL* ux,
                              SM_REAL* uy) {
  SM_REAL fx, fy, tx, ty;
  sm2_vertex(t, from, &fx, &fy);
  sm2_vertex(t, to, &tx, &ty);
  {
    SM_REAL x = tx - fx, y = ty - fy;
    const SM_REAL len = SM_SQRT(x * x + y * y);
    *ux = x / len;
    *uy = y / len;
  }
}

/* Door in: the ray, on edge `edge` of t (from vertex `from` to `to`), enters the neighbour `next`
 * with the components `along` the edge (unit u) and `across` it (out of t, into `next`). The
 * neighbour's frame holds the same edge with the same length, running the other way: its vertex
 * neighbour_edge is our `to`. */
SM_FUNC SM_INT sm2_door_in(SM_GLOBAL const Sm2Triangle* triangles, const Sm2Triangle* t,
                           SM_INT edge, SM_INT next, SM_REAL along, SM_REAL across, Sm2Ray* ray) {
  const SM_INT from = edge, to = (edge + 1) % 3;
  const Sm2Triangle n = triangles[next];
  const SM_INT ne = t->neighbour_edge[edge];
  SM_REAL vx, vy; /* our u, in the neighbour's frame */
  sm2_unit_between(&n, (ne + 1) % 3, ne, &vx, &vy);
  ray->dx = along * vx + across * vy;
  ray->dy = along * vy - across * vx;
  {
    const SM_REAL norm = SM_SQRT(ray->dx * ray->dx + ray->dy * ray->dy);
    ray->dx /= norm;
    ray->dy /= norm;
  }
  {
    const SM_REAL b_from = ray->b[from], b_to = ray->b[to];
    ray->b[ne] = b_to;
    ray->b[(ne + 1) % 3] = b_from;
    ray->b[(ne + 2) % 3] = 0;
  }
  ray->triangle = next;
  ray->crossings += 1;
  return SM_STATUS_RUNNING;
}

/* One step: from the ray's point to the edge it leaves by, and across it. Returns the status
 * (SM_STATUS_RUNNING while the ray goes on). */
SM_FUNC SM_INT sm2_step(SM_GLOBAL const Sm2Triangle* triangles, SM_INT triangle_count,
                        Sm2Ray* ray) {
  SM_CHECK_INDEX(ray->triangle, triangle_count, "triangle");
  const Sm2Triangle t = triangles[ray->triangle];
  SM_REAL rate[3];
  sm2_barycentric_rates(&t, ray->dx, ray->dy, rate);
  SM_REAL best;
  const SM_INT exit_weight = sm2_door_out(ray, rate, &best);
  if (exit_weight < 0 || !SM_ISFINITE(best)) {
    ray->status = SM_STATUS_DEGENERATE;
    return ray->status;
  }
  SM_INT k;
  if (ray->max_length > (SM_REAL)0 && ray->length + best >= ray->max_length) {
    /* The length bound comes first: stop inside this triangle, where it is reached. */
    const SM_REAL s = ray->max_length - ray->length;
    SM_REAL sum = 0;
    for (k = 0; k < 3; ++k) {
      ray->b[k] += s * rate[k];
      if (ray->b[k] < 0) ray->b[k] = 0;
      sum += ray->b[k];
    }
    for (k = 0; k < 3; ++k) ray->b[k] /= sum;
    ray->length = ray->max_length;
    ray->status = SM_STATUS_LENGTH;
    return ray->status;
  }
  const SM_INT edge = sm2_move_to_edge(ray, rate, best, exit_weight);
  const SM_INT next = t.neighbour[edge];
  if (next < 0) {
    ray->status = SM_STATUS_BOUNDARY;
    ray->boundary = t.boundary[edge];
    return ray->status;
  }
  SM_CHECK_INDEX(next, triangle_count, "neighbour");
  /* Door in. Along the edge (unit u, from vertex `from` to `to`) and across it (n, pointing out
   * of this triangle, into the next). */
  SM_REAL ux, uy;
  sm2_unit_between(&t, edge, (edge + 1) % 3, &ux, &uy);
  const SM_REAL along = ray->dx * ux + ray->dy * uy;
  const SM_REAL across = ray->dx * uy - ray->dy * ux; /* n = (uy, -ux): right of u */
  return sm2_door_in(triangles, &t, edge, next, along, across, ray);
}

/* The smooth geodesic model (docs/spaces_2d.md, "Smooth geodesics"): the 2D form of walk_smooth.h.
 * The surface carries one unit normal per vertex (exact from the space's definition, or
 * estimated from the mesh), interpolated linearly inside each triangle. A ray entering a triangle
 * at p0 with in-plane direction D leaves it at p1 (the flat walk's door out); with a and b the
 * unit interpolated normals at p0 and p1 and N the triangle's own normal:
 *   lift:    S = D + sigma N, sigma = -(D.a) / (N.a), the tangent of the smooth surface at p0;
 *   turn:    S' = S - ((a+b).S / (1 + a.b)) (a+b) + 2 (a.S) b, the minimal rotation carrying a to
 *            b (a.S = 0 here);
 *   project: onto the next triangle's plane through the hinge of the shared edge.
 *
 * Per triangle, in its frame (x, y as sm2_vertex, z along N = x cross y): normal[3 k + c] is
 * component c of vertex k's unit normal. Per edge e: with u the edge's unit vector (from vertex e
 * to e + 1), m = u x N (in this plane, out of this triangle) and m' = u x N' (in the neighbour's
 * plane, into it), hinge_cos[e] = m.m' and hinge_sin[e] = N.m'; a flat hinge (and a boundary
 * edge) holds 1 and 0. smooth == 0 marks a triangle that walks flat (sm2_step): a vertex without
 * a normal (the cone's apex, a crease) or one more than ~84 degrees from N. */
typedef struct {
  SM_REAL normal[9];
  SM_REAL hinge_cos[3];
  SM_REAL hinge_sin[3];
  SM_INT smooth;
} Sm2Smooth;

#define SM2_GEODESIC_FLAT 0
#define SM2_GEODESIC_SMOOTH 1

/* The interpolated normal at weights w (not unit), in the triangle's frame. */
SM_FUNC void sm2_interpolated_normal(const Sm2Smooth* s, const SM_REAL* w, SM_REAL* n) {
  SM_INT c;
  for (c = 0; c < 3; ++c)
    n[c] = w[0] * s->normal[c] + w[1] * s->normal[3 + c] + w[2] * s->normal[6 + c];
  {
    const SM_REAL inv = (SM_REAL)1 / SM_SQRT(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (c = 0; c < 3; ++c) n[c] *= inv;
  }
}

/* The lifted turn of the in-plane direction (dx, dy) from the unit normal a to the unit normal b:
 * S' in the triangle's frame (its z component is along N). */
SM_FUNC void sm2_smooth_turn(const SM_REAL* a, const SM_REAL* b, SM_REAL dx, SM_REAL dy,
                             SM_REAL* turned) {
  const SM_REAL sigma = -(dx * a[0] + dy * a[1]) / a[2];
  const SM_REAL s[3] = {dx, dy, sigma};
  const SM_REAL ab[3] = {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
  const SM_REAL one_ab = (SM_REAL)1 + a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const SM_REAL x = (ab[0] * s[0] + ab[1] * s[1] + ab[2] * s[2]) / one_ab;
  /* a.S = 0 by the lift, so the 2 (a.S) b term drops out. */
  SM_INT c;
  for (c = 0; c < 3; ++c) turned[c] = s[c] - x * ab[c];
}

/* One step of the smooth model: sm2_step's door out, with the direction turned from the entry to
 * the exit normal and, at the edge, projected onto the neighbour's plane (door in). The entry
 * normal is interpolated again in each triangle: both sides of an edge hold the same two vertex
 * normals, so it is the exit normal of the step before, seen through the hinge. */
SM_FUNC SM_INT sm2_step_smooth(SM_GLOBAL const Sm2Triangle* triangles,
                               SM_GLOBAL const Sm2Smooth* smooth, SM_INT triangle_count,
                               Sm2Ray* ray) {
  SM_CHECK_INDEX(ray->triangle, triangle_count, "triangle");
  const Sm2Smooth s = smooth[ray->triangle];
  if (s.smooth == 0) return sm2_step(triangles, triangle_count, ray);
  const Sm2Triangle t = triangles[ray->triangle];
  SM_REAL rate[3];
  sm2_barycentric_rates(&t, ray->dx, ray->dy, rate);
  SM_REAL best;
  const SM_INT exit_weight = sm2_door_out(ray, rate, &best);
  if (exit_weight < 0 || !SM_ISFINITE(best) ||
      (ray->max_length > (SM_REAL)0 && ray->length + best >= ray->max_length))
    return sm2_step(triangles, triangle_count, ray); /* degenerate or stopping inside: as flat */
  SM_REAL a[3], bn[3], turned[3];
  sm2_interpolated_normal(&s, ray->b, a);
  const SM_INT edge = sm2_move_to_edge(ray, rate, best, exit_weight);
  sm2_interpolated_normal(&s, ray->b, bn);
  sm2_smooth_turn(a, bn, ray->dx, ray->dy, turned);
  SM_REAL ux, uy;
  sm2_unit_between(&t, edge, (edge + 1) % 3, &ux, &uy);
  const SM_REAL along = turned[0] * ux + turned[1] * uy;
  const SM_REAL across = turned[0] * uy - turned[1] * ux; /* along m = (uy, -ux), out of here */
  if (!(across > (SM_REAL)0)) {
    /* The turn carried a ray that met the edge almost tangentially back into this triangle: the
     * smooth geodesic grazes the edge without crossing it. It goes on here, from the edge, and
     * the next step picks another exit (the weight of this edge now grows). */
    const SM_REAL norm = SM_SQRT(turned[0] * turned[0] + turned[1] * turned[1]);
    if (!(norm > (SM_REAL)0)) {
      ray->status = SM_STATUS_DEGENERATE;
      return ray->status;
    }
    ray->dx = turned[0] / norm;
    ray->dy = turned[1] / norm;
    return SM_STATUS_RUNNING;
  }
  const SM_INT next = t.neighbour[edge];
  if (next < 0) {
    ray->status = SM_STATUS_BOUNDARY;
    ray->boundary = t.boundary[edge];
    return ray->status;
  }
  SM_CHECK_INDEX(next, triangle_count, "neighbour");
  /* The projection onto the neighbour's plane: along the edge unchanged, across it through the
   * hinge. A ray turned back across the edge by the projection (its normal part outweighs its
   * tiny across part) crosses as the flat walk does, unfolded, which keeps it going. */
  SM_REAL across_next = across * s.hinge_cos[edge] + turned[2] * s.hinge_sin[edge];
  if (!(across_next > (SM_REAL)0)) across_next = across;
  return sm2_door_in(triangles, &t, edge, next, along, across_next, ray);
}

/* One step in a geodesic model (SM2_GEODESIC_*). */
SM_FUNC SM_INT sm2_step_model(SM_GLOBAL const Sm2Triangle* triangles,
                              SM_GLOBAL const Sm2Smooth* smooth, SM_INT triangle_count, Sm2Ray* ray,
                              SM_INT model) {
  if (model == SM2_GEODESIC_SMOOTH) return sm2_step_smooth(triangles, smooth, triangle_count, ray);
  return sm2_step(triangles, triangle_count, ray);
}

/* Walks until the ray leaves the surface, reaches its max_length, degenerates or takes max_steps
 * steps. */
SM_FUNC void sm2_walk(SM_GLOBAL const Sm2Triangle* triangles, SM_INT triangle_count, Sm2Ray* ray,
                      SM_INT max_steps) {
  SM_INT step;
  ray->status = SM_STATUS_RUNNING;
  for (step = 0; step < max_steps; ++step)
    if (sm2_step(triangles, triangle_count, ray) != SM_STATUS_RUNNING) return;
  ray->status = SM_STATUS_MAX_STEPS;
}

/* sm2_walk in a geodesic model (SM2_GEODESIC_*). */
SM_FUNC void sm2_walk_model(SM_GLOBAL const Sm2Triangle* triangles,
                            SM_GLOBAL const Sm2Smooth* smooth, SM_INT triangle_count, Sm2Ray* ray,
                            SM_INT max_steps, SM_INT model) {
  SM_INT step;
  ray->status = SM_STATUS_RUNNING;
  for (step = 0; step < max_steps; ++step)
    if (sm2_step_model(triangles, smooth, triangle_count, ray, model) != SM_STATUS_RUNNING) return;
  ray->status = SM_STATUS_MAX_STEPS;
}

/* One recorded point of a path: where the ray is after a step (its triangle and weights) and the
 * metric length so far. */
typedef struct {
  SM_INT triangle;
  SM_REAL b[3];
  SM_REAL length;
} Sm2PathPoint;

/* Point `index` of a path, kept only while it fits the `capacity` points the host gave the ray. */
SM_FUNC void sm2_record_point(SM_GLOBAL Sm2PathPoint* points, SM_INT capacity, SM_INT index,
                              const Sm2Ray* ray) {
  if (index >= capacity) return;
  points[index].triangle = ray->triangle;
  points[index].b[0] = ray->b[0];
  points[index].b[1] = ray->b[1];
  points[index].b[2] = ray->b[2];
  points[index].length = ray->length;
}

/* sm2_walk_model that records the start, the point after every step (each crossing) and the end
 * into `points` (room for `capacity`). Returns how many points the path has: more than capacity
 * when it overflowed, in which case the first `capacity` are kept and the walk still runs to its
 * end, so that the end state is right and the host knows exactly how much room a rerun needs. */
SM_FUNC SM_INT sm2_walk_recorded(SM_GLOBAL const Sm2Triangle* triangles,
                                 SM_GLOBAL const Sm2Smooth* smooth, SM_INT triangle_count,
                                 Sm2Ray* ray, SM_INT max_steps, SM_INT model,
                                 SM_GLOBAL Sm2PathPoint* points, SM_INT capacity) {
  SM_INT count = 0, step;
  ray->status = SM_STATUS_RUNNING;
  sm2_record_point(points, capacity, count++, ray);
  for (step = 0; step < max_steps; ++step) {
    const SM_INT status = sm2_step_model(triangles, smooth, triangle_count, ray, model);
    sm2_record_point(points, capacity, count++, ray);
    if (status != SM_STATUS_RUNNING) return count;
  }
  ray->status = SM_STATUS_MAX_STEPS;
  return count;
}
