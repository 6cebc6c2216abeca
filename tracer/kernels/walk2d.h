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

/* One step: from the ray's point to the edge it leaves by, and across it. Returns the status
 * (SM_STATUS_RUNNING while the ray goes on). */
SM_FUNC SM_INT sm2_step(SM_GLOBAL const Sm2Triangle* triangles, SM_INT triangle_count,
                        Sm2Ray* ray) {
  SM_CHECK_INDEX(ray->triangle, triangle_count, "triangle");
  const Sm2Triangle t = triangles[ray->triangle];
  SM_REAL rate[3];
  sm2_barycentric_rates(&t, ray->dx, ray->dy, rate);
  /* Door out: the weight that reaches 0 first. Weight k vanishes on edge (k + 1) % 3. The edge
   * the ray came in by has a weight of 0 that grows, so it is never chosen again. */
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
  if (exit_weight < 0 || !SM_ISFINITE(best)) {
    ray->status = SM_STATUS_DEGENERATE;
    return ray->status;
  }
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
  for (k = 0; k < 3; ++k) ray->b[k] += best * rate[k];
  ray->b[exit_weight] = 0;
  ray->length += best;
  const SM_INT edge = (exit_weight + 1) % 3;
  const SM_INT from = edge, to = (edge + 1) % 3;
  {
    /* Keep the point on the edge exactly: clamp and renormalise the two weights left. */
    SM_REAL bf = ray->b[from] > 0 ? ray->b[from] : (SM_REAL)0;
    SM_REAL bt = ray->b[to] > 0 ? ray->b[to] : (SM_REAL)0;
    const SM_REAL sum = bf + bt;
    ray->b[from] = bf / sum;
    ray->b[to] = bt / sum;
  }
  const SM_INT next = t.neighbour[edge];
  if (next < 0) {
    ray->status = SM_STATUS_BOUNDARY;
    ray->boundary = t.boundary[edge];
    return ray->status;
  }
  SM_CHECK_INDEX(next, triangle_count, "neighbour");
  /* Door in. Along the edge (unit u, from vertex `from` to `to`) and across it (n, pointing out
   * of this triangle, into the next). */
  SM_REAL fx, fy, tx, ty;
  sm2_vertex(&t, from, &fx, &fy);
  sm2_vertex(&t, to, &tx, &ty);
  SM_REAL ux = tx - fx, uy = ty - fy;
  SM_REAL len = SM_SQRT(ux * ux + uy * uy);
  ux /= len;
  uy /= len;
  const SM_REAL along = ray->dx * ux + ray->dy * uy;
  const SM_REAL across = ray->dx * uy - ray->dy * ux; /* n = (uy, -ux): right of u */
  const Sm2Triangle n = triangles[next];
  const SM_INT ne = t.neighbour_edge[edge];
  /* The neighbour runs the shared edge the other way: its vertex ne is our `to`. */
  SM_REAL ax, ay, bx, by;
  sm2_vertex(&n, ne, &ax, &ay);
  sm2_vertex(&n, (ne + 1) % 3, &bx, &by);
  SM_REAL vx = ax - bx, vy = ay - by; /* our u, in the neighbour's frame */
  len = SM_SQRT(vx * vx + vy * vy);
  vx /= len;
  vy /= len;
  ray->dx = along * vx + across * vy;
  ray->dy = along * vy - across * vx;
  {
    const SM_REAL norm = SM_SQRT(ray->dx * ray->dx + ray->dy * ray->dy);
    ray->dx /= norm;
    ray->dy /= norm;
  }
  const SM_REAL b_from = ray->b[from], b_to = ray->b[to];
  ray->b[ne] = b_to;
  ray->b[(ne + 1) % 3] = b_from;
  ray->b[(ne + 2) % 3] = 0;
  ray->triangle = next;
  ray->crossings += 1;
  return SM_STATUS_RUNNING;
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
