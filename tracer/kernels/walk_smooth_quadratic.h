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
 * turns telescope as in the linear model. The hinges and `carry` are walk_smooth.h's. normal[0]
 * == 0 marks a tet that walks flat (a vertex without a normal, or no records at all).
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
 * throws rays that pass the horizon's slivers into the horizon.
 *
 * Cost (docs/tracer.md, "Quadratic normals"): a step evaluates the field once, at its exit, and
 * only there on the exit face's six nodes with the three tangent rows the slot reads; the exit
 * normal goes on in the ray as the next step's entry normal, as in the linear model (the field is
 * the same vector on both sides of a carried face, so this changes results only by rounding).
 * Flat and unturned tets have no field: their steps carry no normal out (the next smooth tet
 * evaluates its entry normal), whatever normal a neighbour's carry bit brought in. */

typedef struct {
  SM_REAL normal[10];
  SM_REAL tangent[40];
  SM_REAL hinge_cos[4];
  SM_REAL hinge_sin[4];
  SM_INT carry;
} sm_tet_smooth_quadratic;

/* The model code of the quadratic field (beside walk_smooth.h's SM_GEODESIC_*). */
#define SM_GEODESIC_SMOOTH_QUADRATIC 3
/* normal[0] of a tet the ray crosses unturned (above). */
#define SM_QUADRATIC_UNTURNED SM_SMOOTH_UNTURNED

/* The edge node of local vertices i and j (either order) at 4 i + j; -1 on the diagonal. */
SM_CONSTANT SM_INT sm_edge_node[16] = {-1, 4, 5, 6, 4, -1, 7, 8, 5, 7, -1, 9, 6, 8, 9, -1};

/* The field's contribution of one node k with shape value phi: alpha and the tangential weight
 * changes at the slot's vertices b, c, e (the slot's direction components; the weight change at
 * its vertex a is their negated sum, which no step reads). */
#define SM_QUADRATIC_NODE(k, phi)          \
  do {                                     \
    const SM_REAL phi_ = (phi);            \
    const SM_INT k_ = (k);                 \
    alpha += phi_ * s->normal[k_];         \
    tu += phi_ * s->tangent[10 * vb + k_]; \
    tv += phi_ * s->tangent[10 * vc + k_]; \
    tw += phi_ * s->tangent[10 * ve + k_]; \
  } while (0)

/* The quadratic field at barycentric position p of slot `slot`: its component along the facet
 * normal (returned) and its tangential part as a barycentric direction of the slot. All ten
 * nodes: for a point inside the tet (a ray's first step, or one after a face the normal is not
 * carried across). */
SM_FUNC SM_REAL sm_interpolated_normal_quadratic(const SM_GLOBAL sm_tet_smooth_quadratic* s,
                                                 SM_INT slot, sm_vec3 p, sm_vec3* tangent) {
  /* Through the slot's vertex indices rather than an indexed private array of weights, which a
   * GPU compiler would keep in memory (as walk_smooth.h's sm_interpolated_normal). */
  const SM_INT va = sm_slot_vertices[4 * slot + 0];
  const SM_INT vb = sm_slot_vertices[4 * slot + 1];
  const SM_INT vc = sm_slot_vertices[4 * slot + 2];
  const SM_INT ve = sm_slot_vertices[4 * slot + 3];
  const SM_REAL la = (SM_REAL)1 - p.u - p.v - p.w;
  SM_REAL alpha = (SM_REAL)0, tu = (SM_REAL)0, tv = (SM_REAL)0, tw = (SM_REAL)0;
  SM_QUADRATIC_NODE(va, la * ((SM_REAL)2 * la - (SM_REAL)1));
  SM_QUADRATIC_NODE(vb, p.u * ((SM_REAL)2 * p.u - (SM_REAL)1));
  SM_QUADRATIC_NODE(vc, p.v * ((SM_REAL)2 * p.v - (SM_REAL)1));
  SM_QUADRATIC_NODE(ve, p.w * ((SM_REAL)2 * p.w - (SM_REAL)1));
  SM_QUADRATIC_NODE(sm_edge_node[4 * va + vb], (SM_REAL)4 * la * p.u);
  SM_QUADRATIC_NODE(sm_edge_node[4 * va + vc], (SM_REAL)4 * la * p.v);
  SM_QUADRATIC_NODE(sm_edge_node[4 * va + ve], (SM_REAL)4 * la * p.w);
  SM_QUADRATIC_NODE(sm_edge_node[4 * vb + vc], (SM_REAL)4 * p.u * p.v);
  SM_QUADRATIC_NODE(sm_edge_node[4 * vb + ve], (SM_REAL)4 * p.u * p.w);
  SM_QUADRATIC_NODE(sm_edge_node[4 * vc + ve], (SM_REAL)4 * p.v * p.w);
  *tangent = sm_vec(tu, tv, tw);
  return alpha;
}

/* The field at point p of exit face `exit_face` (SM_EXIT_*) of slot `slot`: only the face's three
 * vertex and three edge nodes, whose shape values are the only ones not zero there (p is on the
 * face up to rounding: its weight at the opposite vertex is taken as 0). Branch-free (the exit
 * face is data), and the six terms summed pairwise, which shortens the step's dependency chain
 * (one ray's steps follow each other, so their latency is what the walk pays). */
SM_FUNC SM_REAL sm_face_normal_quadratic(const SM_GLOBAL sm_tet_smooth_quadratic* s, SM_INT slot,
                                         SM_INT exit_face, sm_vec3 p, sm_vec3* tangent) {
  const SM_INT va = sm_slot_vertices[4 * slot + 0];
  const SM_INT vb = sm_slot_vertices[4 * slot + 1];
  const SM_INT vc = sm_slot_vertices[4 * slot + 2];
  const SM_INT ve = sm_slot_vertices[4 * slot + 3];
  /* Exit face f leaves out slot vertex 3 - f (the base face w = 0, the pair face v = 0, the
   * previous pair's u = 0, the next pair's 1 - u - v - w = 0); the face's vertices x, y, z are
   * the other three in slot order, with their weights. */
  const SM_INT drop = 3 - exit_face;
  const SM_REAL wu = drop == 1 ? (SM_REAL)0 : p.u;
  const SM_REAL wv = drop == 2 ? (SM_REAL)0 : p.v;
  const SM_REAL ww = drop == 3 ? (SM_REAL)0 : p.w;
  const SM_REAL wa = (SM_REAL)1 - wu - wv - ww;
  const SM_INT x = drop == 0 ? vb : va;
  const SM_INT y = drop <= 1 ? vc : vb;
  const SM_INT z = drop <= 2 ? ve : vc;
  const SM_REAL lx = drop == 0 ? wu : wa;
  const SM_REAL ly = drop <= 1 ? wv : wu;
  const SM_REAL lz = drop <= 2 ? ww : wv;
  const SM_INT kxy = sm_edge_node[4 * x + y];
  const SM_INT kxz = sm_edge_node[4 * x + z];
  const SM_INT kyz = sm_edge_node[4 * y + z];
  const SM_REAL px = lx * ((SM_REAL)2 * lx - (SM_REAL)1);
  const SM_REAL py = ly * ((SM_REAL)2 * ly - (SM_REAL)1);
  const SM_REAL pz = lz * ((SM_REAL)2 * lz - (SM_REAL)1);
  const SM_REAL pxy = (SM_REAL)4 * lx * ly;
  const SM_REAL pxz = (SM_REAL)4 * lx * lz;
  const SM_REAL pyz = (SM_REAL)4 * ly * lz;
#define SM_FACE_SUM(r) \
  ((px * (r)[x] + py * (r)[y]) + (pz * (r)[z] + pxy * (r)[kxy]) + (pxz * (r)[kxz] + pyz * (r)[kyz]))
  const SM_GLOBAL SM_REAL* n = s->normal;
  const SM_GLOBAL SM_REAL* tb = s->tangent + 10 * vb;
  const SM_GLOBAL SM_REAL* tc = s->tangent + 10 * vc;
  const SM_GLOBAL SM_REAL* te = s->tangent + 10 * ve;
  *tangent = sm_vec(SM_FACE_SUM(tb), SM_FACE_SUM(tc), SM_FACE_SUM(te));
  return SM_FACE_SUM(n);
#undef SM_FACE_SUM
}
#undef SM_QUADRATIC_NODE

/* A unit normal of the quadratic field (walk_smooth.h's sm_normal) from its parts in the frame
 * of base b. */
SM_FUNC sm_normal sm_normal_from_parts(const SM_GLOBAL sm_base* b, SM_REAL alpha, sm_vec3 t) {
  sm_normal n;
  n.alpha = alpha;
  n.t = t;
  n.c = sm_to_cartesian(b, t);
  n.len = SM_SQRT(alpha * alpha + sm_dot3(n.c, n.c));
  n.inv = (SM_REAL)1 / n.len;
  return n;
}

/* The quadratic field's normal at a point p inside the tet of slot `slot` (base b). */
SM_FUNC sm_normal sm_normal_at_quadratic(const SM_GLOBAL sm_base* b,
                                         const SM_GLOBAL sm_tet_smooth_quadratic* s, SM_INT slot,
                                         sm_vec3 p) {
  sm_vec3 t;
  const SM_REAL alpha = sm_interpolated_normal_quadratic(s, slot, p, &t);
  return sm_normal_from_parts(b, alpha, t);
}

/* The quadratic field's normal at the exit point p on face `exit_face`. */
SM_FUNC sm_normal sm_exit_normal_quadratic(const SM_GLOBAL sm_base* b,
                                           const SM_GLOBAL sm_tet_smooth_quadratic* s, SM_INT slot,
                                           SM_INT exit_face, sm_vec3 p) {
  sm_vec3 t;
  const SM_REAL alpha = sm_face_normal_quadratic(s, slot, exit_face, p, &t);
  return sm_normal_from_parts(b, alpha, t);
}

/* The normal where a quadratic step of `ray` starts: the one the previous step carried in, else
 * the field at the ray's position (sm_entry_normal of walk_smooth.h for this field). */
SM_FUNC sm_normal sm_entry_normal_quadratic(const SM_GLOBAL sm_base* b,
                                            const SM_GLOBAL sm_tet_smooth_quadratic* s, SM_INT slot,
                                            const sm_ray* ray) {
  if (!(ray->normal_alpha > (SM_REAL)0)) return sm_normal_at_quadratic(b, s, slot, ray->pos);
  sm_normal n;
  n.t = ray->normal_t;
  n.c = ray->normal_c;
  n.alpha = ray->normal_alpha;
  n.inv = ray->normal_inv;
  n.len = (SM_REAL)0; /* not carried: the turn reads only the exit normal's */
  return n;
}

/* sm_unturned_motion_of for an unturned tet of the quadratic records (N's row in
 * tangent[16..19]). */
SM_FUNC sm_vec3 sm_unturned_motion_quadratic(const SM_GLOBAL sm_tet_smooth_quadratic* s,
                                             SM_INT slot, sm_vec3 d, SM_REAL sigma) {
  return sm_unturned_motion_of(s->tangent, s->tangent[16], s->tangent[17], s->tangent[18],
                               s->tangent[19], slot, d, sigma);
}

/* The direction a quadratic step from `ray` moves its position along: the ray's own, or in an
 * unturned tet sm_unturned_motion_quadratic's. */
SM_FUNC sm_vec3 sm_quadratic_motion(const SM_GLOBAL sm_tet_smooth_quadratic* s, const sm_ray* ray) {
  if (!(s->normal[0] < (SM_REAL)0)) return ray->dir;
  return sm_unturned_motion_quadratic(s, ray->base % 12, ray->dir, ray->out_of_plane);
}

/* One step: walk_smooth.h's sm_walk_step_smooth (lifted turn, same grazing and passage rules,
 * the exit normal carried on) with the quadratic field. A tet marked flat takes walk.h's step
 * unchanged; one marked unturned walk_smooth.h's sm_walk_step_unturned. Every passage through a
 * hinge leaves the ray the component of its tangent along the new tet's facet normal
 * (out_of_plane); neither a flat nor an unturned tet carries a normal out. */
SM_FUNC void sm_walk_step_smooth_quadratic(const SM_GLOBAL sm_base* bases,
                                           const SM_GLOBAL sm_tet_smooth_quadratic* smooth,
                                           const SM_GLOBAL SM_INT* face_boundary, sm_ray* ray) {
  SM_CHECK_INDEX(ray->base, ray->base_count, "base");
  const SM_INT slot = ray->base % 12;
  const SM_INT tet = ray->base / 12;
  const SM_GLOBAL sm_tet_smooth_quadratic* s = &smooth[tet];
  if (!(s->normal[0] > (SM_REAL)0)) {
    if (s->normal[0] < (SM_REAL)0) {
      sm_walk_step_unturned(bases, face_boundary, s->hinge_cos, s->hinge_sin,
                            sm_unturned_motion_quadratic(s, slot, ray->dir, ray->out_of_plane),
                            ray);
      return;
    }
    ray->out_of_plane = (SM_REAL)0; /* the flat passage unfolds the in-tet direction alone */
    ray->normal_alpha = (SM_REAL)0; /* the next smooth tet evaluates its entry normal */
    sm_walk_step(bases, face_boundary, ray);
    return;
  }
  const SM_GLOBAL sm_base* b = &bases[ray->base];
  sm_vec3 cd, p;
  const SM_INT exit_face = sm_smooth_step_to_exit(b, ray, &cd, &p);
  if (exit_face < 0) return;
  const sm_normal na = sm_entry_normal_quadratic(b, s, slot, ray);
  const sm_normal nb = sm_exit_normal_quadratic(b, s, slot, exit_face, p);
  SM_REAL normal_part;
  const sm_vec3 d =
      sm_smooth_turn_cartesian(&na, &nb, ray->dir, cd, SM_GEODESIC_SMOOTH, &normal_part);
  sm_smooth_step_exit(bases, face_boundary, s->hinge_cos, s->hinge_sin, s->carry, &nb, exit_face, p,
                      d, normal_part, d, ray);
}
