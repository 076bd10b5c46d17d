// dbm — the per-beam DBM update over many beams at once, on arrays
// (structure of arrays): the same model as update_beam() (beam_update.hpp,
// paper 2.5), written so that the compiler vectorises the loop over beams.
//
// Use it when the host stores its beams in bulk and calls one loop per step
// (dbm::lattice::integrator does); use update_beam() for one beam at a time.
// Differences from update_beam(), and why:
//  - no branch per beam: every case (the transport switch, the three tilt
//    cases, the torsion bisector, broken beams, closure, initiation and
//    cut-off) is computed as a select, so beams in any state share one
//    instruction stream;
//  - atan2 and exp are detail::branch_free_atan2 / branch_free_exp (plain
//    arithmetic; 2-3 ulp and 1 ulp from libm, detail/branch_free_math.hpp), and the
//    stiffness factors are stored premultiplied (E A / L0, 2 E I / L0, G J / L0):
//    the results agree with update_beam() to rounding, not bit for bit
//    (tests/unit/test_beam_arrays.cpp);
//  - damage, broken flag and dissipated energies live in the arrays
//    (broken as 0 or 1 in T, so that it is selected like the rest).
// Vectorisation needs -fno-math-errno (else sqrt keeps a scalar errno branch)
// and -fno-trapping-math (else GCC 12 does not if-convert the loop's selects and
// comparisons), plus a vector instruction set; without them the loop runs
// scalar (docs/performance.md).
#pragma once

#include <dbm/beam_update.hpp>
#include <dbm/detail/branch_free_math.hpp>

#include <cmath>
#include <cstddef>
#include <vector>

namespace dbm {

/// Everything update_beams() reads and writes per beam, one array per field.
template <class T>
struct beam_arrays {
  std::vector<int> i, j;                                  ///< element indices
  std::vector<T> r1w, r1x, r1y, r1z, r2w, r2x, r2y, r2z;  ///< rest frames (beam_bond)
  std::vector<T> L0;
  std::vector<T> EA_L0, EI2_L0, GJ_L0;  ///< E0 A / L0, 2 E0 I / L0, G J / L0
  std::vector<T> K_I, K_shear, K_bending, K_torsion, delta_e_I, delta_e_II, G_f_I, G_f_II, radius;
  std::vector<T> K_closure;  ///< E0 A_voronoi / L0: K_closure of eq 14 is D times this
  std::vector<T> one_minus_D, broken, dissipated_I, dissipated_II;  ///< state (broken: 0 or 1)
  std::vector<T> damage_factor;  ///< F_D (paper section 4); read only with effect::damage_factor

  std::size_t size() const { return i.size(); }

  void reserve(std::size_t n) {
    for (auto* v : {&i, &j}) v->reserve(n);
    for (auto* v : fields()) v->reserve(n);
  }

  /// Appends a beam set up by make_damaging_beam().
  void push_back(const damaging_beam<T>& b) {
    const beam_properties<T>& p = b.bond.props;
    i.push_back(b.bond.i);
    j.push_back(b.bond.j);
    const Eigen::Quaternion<T>&q1 = b.bond.rest_frame_1, &q2 = b.bond.rest_frame_2;
    r1w.push_back(q1.w()), r1x.push_back(q1.x()), r1y.push_back(q1.y()), r1z.push_back(q1.z());
    r2w.push_back(q2.w()), r2x.push_back(q2.x()), r2y.push_back(q2.y()), r2z.push_back(q2.z());
    L0.push_back(p.L0);
    EA_L0.push_back(p.E0 * p.area() / p.L0);
    EI2_L0.push_back(T(2) * p.E0 * p.second_moment() / p.L0);
    GJ_L0.push_back(p.shear_modulus() * p.polar_moment() / p.L0);
    const pseudo_mode_constants<T>& c = b.modes;
    K_I.push_back(c.K_I), K_shear.push_back(c.K_shear), K_bending.push_back(c.K_bending);
    K_torsion.push_back(c.K_torsion), delta_e_I.push_back(c.delta_e_I);
    delta_e_II.push_back(c.delta_e_II), G_f_I.push_back(c.G_f_I), G_f_II.push_back(c.G_f_II);
    radius.push_back(c.radius);
    K_closure.push_back(p.E0 * b.A_voronoi / p.L0);
    one_minus_D.push_back(b.damage.one_minus_D);
    broken.push_back(b.damage.broken ? T(1) : T(0));
    dissipated_I.push_back(b.dissipated_I);
    dissipated_II.push_back(b.dissipated_II);
    damage_factor.push_back(b.damage_factor);
  }

  /// Copies beam k's state (damage, dissipated energies) into b.
  void get_state(std::size_t k, damaging_beam<T>& b) const {
    b.damage.one_minus_D = one_minus_D[k];
    b.damage.broken = broken[k] != T(0);
    b.dissipated_I = dissipated_I[k];
    b.dissipated_II = dissipated_II[k];
  }
  /// Sets beam k's state from b.
  void set_state(std::size_t k, const damaging_beam<T>& b) {
    one_minus_D[k] = b.damage.one_minus_D;
    broken[k] = b.damage.broken ? T(1) : T(0);
    dissipated_I[k] = b.dissipated_I;
    dissipated_II[k] = b.dissipated_II;
  }

  /// Bytes per beam of these arrays (memory; a step without
  /// effect::damage_factor does not touch damage_factor, one T of them).
  static constexpr std::size_t bytes_per_beam() { return 2 * sizeof(int) + 27 * sizeof(T); }

private:
  std::vector<std::vector<T>*> fields() {
    return {&r1w,       &r1x,       &r1y,       &r1z,         &r2w,          &r2x,
            &r2y,       &r2z,       &L0,        &EA_L0,       &EI2_L0,       &GJ_L0,
            &K_I,       &K_shear,   &K_bending, &K_torsion,   &delta_e_I,    &delta_e_II,
            &G_f_I,     &G_f_II,    &radius,    &K_closure,   &one_minus_D,  &broken,
            &dissipated_I, &dissipated_II, &damage_factor};
  }
};

/// update_beams() output: the beam's force on element 1 (on element 2 it is
/// the opposite) and its moments on each end, world frame, one array per
/// component.
template <class T>
struct beam_load_arrays {
  std::vector<T> fx, fy, fz, m1x, m1y, m1z, m2x, m2y, m2z;
  void resize(std::size_t n) {
    for (auto* v : {&fx, &fy, &fz, &m1x, &m1y, &m1z, &m2x, &m2y, &m2z}) v->assign(n, T(0));
  }
  static constexpr std::size_t bytes_per_beam() { return 9 * sizeof(T); }
};

namespace detail {

/// Tilt of the unit end axis (ax, ay, az) from e_x in the frame (ex, ey, ez):
/// detail::tilt() with its three cases as selects.
template <class T>
DBM_INLINE void tilt_select(T ax, T ay, T az, const T* ex, const T* ey, const T* ez,
                            T& theta_y, T& theta_z, T& slope_y, T& slope_z) {
  const T c = ax * ex[0] + ay * ex[1] + az * ex[2];
  const T y = ax * ey[0] + ay * ey[1] + az * ey[2];
  const T z = ax * ez[0] + ay * ez[1] + az * ez[2];
  const T s2 = y * y + z * z;
  const T s = std::sqrt(s2);
  // Bitwise & and | on the conditions (no short circuit: masks for the vectoriser).
  const bool small = (c > T(0)) & (s2 < T(1e-8));
  const bool reversed = !(s2 > T(0)) & !small;
  const T k_series = T(1) + s2 * (T(1) / T(6) + s2 * (T(3) / T(40)));
  // 1/s (for k and the cap) and 1/c (for the slopes) from one division (a
  // division is long, on this loop's dependent chain: docs/performance.md).  1/c is only
  // used when the slope is within the cap, s < cap c, which needs c > 1/cap
  // roughly (the axis is a unit vector); below 1e-4 (cap = 1e3) c is replaced
  // by 1, so the product s_safe c_safe never underflows where 1/s would not.
  const T s_safe = s > T(0) ? s : T(1);
  const T c_safe = c > T(1e-4) ? c : T(1);
  const T inv_sc = T(1) / (s_safe * c_safe);
  const T inv_s = c_safe * inv_sc, inv_c = s_safe * inv_sc;
  const T k_general = branch_free_atan2(s, c) * inv_s;
  const T k = small ? k_series : k_general;
  const T cap = T(max_end_slope);
  const bool within = small | (s < cap * c);
  const T sat = cap * inv_s;
  // Every candidate computed, then selected: a select between two computed
  // values needs no -fno-trapping-math to be vectorised (arithmetic inside a
  // ?: arm would, as it may only run conditionally).
  const T ty = -k * z, tz = k * y, py = y * inv_c, pz = z * inv_c, qy = sat * y, qz = sat * z;
  theta_y = reversed ? T(0) : ty;
  theta_z = reversed ? pi<T>() : tz;
  const T sy = within ? py : qy, sz = within ? pz : qz;
  slope_y = reversed ? cap : sy;
  slope_z = reversed ? T(0) : sz;
}

/// Columns 0 and 1 of the rotation matrix of the unit quaternion q1 * q2.
template <class T>
DBM_INLINE void frame_axes(T w1, T x1, T y1, T z1, T w2, T x2, T y2, T z2, T* a, T* u) {
  const T w = w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2;
  const T x = w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2;
  const T y = w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2;
  const T z = w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2;
  a[0] = T(1) - T(2) * (y * y + z * z);
  a[1] = T(2) * (x * y + w * z);
  a[2] = T(2) * (x * z - w * y);
  u[0] = T(2) * (x * y - w * z);
  u[1] = T(1) - T(2) * (x * x + z * z);
  u[2] = T(2) * (y * z + w * x);
}

/// detail::transport() with its switch as a select: u carried onto the plane
/// normal to e by the minimal rotation a -> e, not normalised (the caller
/// normalises both ends with one division); returns |w|^2, at least about
/// 1e-12.  The carried vector is formed times (1 + a.e) > 1e-6, which the
/// normalisation removes: no division for the coefficient (a division is long
/// and sits on the loop's dependent chain, docs/performance.md).
template <class T>
DBM_INLINE T transport_select(const T* a, const T* u, const T* e, T* w) {
  const T one_plus_c = T(1) + a[0] * e[0] + a[1] * e[1] + a[2] * e[2];
  const bool regular = one_plus_c > T(1e-6);
  const T eu = e[0] * u[0] + e[1] * u[1] + e[2] * u[2];
  for (int k = 0; k < 3; ++k) {
    const T carried = one_plus_c * u[k] - eu * (a[k] + e[k]), reversed = -u[k];
    w[k] = regular ? carried : reversed;
  }
  const T ew = e[0] * w[0] + e[1] * w[1] + e[2] * w[2];
  for (int k = 0; k < 3; ++k) w[k] -= ew * e[k];
  return w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
}

}  // namespace detail

/// The per-beam update of paper 2.5 for beams [begin, end) of b: loads into
/// out (sized for b), damage state of b advanced.  position: x, y, z of each
/// element (3 values per element); orientation: x, y, z, w of each element's
/// unit quaternion (Eigen's coefficient order, 4 values per element).
/// Preconditions as update_beam(): unit quaternions, distinct positions.
template <class Model = model<>, class T>
void update_beams(beam_arrays<T>& b, std::size_t begin, std::size_t end, const T* position,
                  const T* orientation, beam_load_arrays<T>& out) {
  using std::abs;
  using std::sqrt;
  const int* __restrict bi = b.i.data();
  const int* __restrict bj = b.j.data();
  const T* X = position;
  const T* Q = orientation;
  T* __restrict omd_a = b.one_minus_D.data();
  T* __restrict broken_a = b.broken.data();
  T* __restrict dis_I = b.dissipated_I.data();
  T* __restrict dis_II = b.dissipated_II.data();
  T* __restrict fx = out.fx.data();
  T* __restrict fy = out.fy.data();
  T* __restrict fz = out.fz.data();
  T* __restrict m1x = out.m1x.data();
  T* __restrict m1y = out.m1y.data();
  T* __restrict m1z = out.m1z.data();
  T* __restrict m2x = out.m2x.data();
  T* __restrict m2y = out.m2y.data();
  T* __restrict m2z = out.m2z.data();
  // Every array through a restrict pointer: no store can alias a load, which
  // the vectoriser must know.
  const T* __restrict L0a = b.L0.data();
  const T *__restrict r1w = b.r1w.data(), *__restrict r1x = b.r1x.data(),
          *__restrict r1y = b.r1y.data(), *__restrict r1z = b.r1z.data();
  const T *__restrict r2w = b.r2w.data(), *__restrict r2x = b.r2x.data(),
          *__restrict r2y = b.r2y.data(), *__restrict r2z = b.r2z.data();
  const T *__restrict EA_L0 = b.EA_L0.data(), *__restrict EI2_L0 = b.EI2_L0.data(),
          *__restrict GJ_L0 = b.GJ_L0.data();
  const T *__restrict K_I = b.K_I.data(), *__restrict K_shear = b.K_shear.data(),
          *__restrict K_bending = b.K_bending.data(), *__restrict K_torsion = b.K_torsion.data();
  const T *__restrict de_I = b.delta_e_I.data(), *__restrict de_II = b.delta_e_II.data(),
          *__restrict G_I = b.G_f_I.data(), *__restrict G_II = b.G_f_II.data(),
          *__restrict radius = b.radius.data(), *__restrict K_cl = b.K_closure.data();
  const T* __restrict F_D = b.damage_factor.data();

  // One loop without branches, which vectorises; the element states are read
  // by index (gather instructions where the instruction set has them: this
  // measured faster than copying them into contiguous lanes first, 27-30
  // against 36-40 ns per beam).  Iterations are independent (each writes only
  // its beam's entries); the compilers cannot prove it through the many arrays.
#if defined(__clang__)
#pragma clang loop vectorize(assume_safety)
#elif defined(__GNUC__)
#pragma GCC ivdep
#endif
  for (std::size_t k = begin; k < end; ++k) {
    const int p1 = 3 * bi[k], p2 = 3 * bj[k], o1 = 4 * bi[k], o2 = 4 * bj[k];
    // ---- deformation (beam.hpp, deformation()) ----
    T ex[3] = {X[p2] - X[p1], X[p2 + 1] - X[p1 + 1], X[p2 + 2] - X[p1 + 2]};
    const T L = sqrt(ex[0] * ex[0] + ex[1] * ex[1] + ex[2] * ex[2]);
    const T inv_L = T(1) / L;
    for (int c = 0; c < 3; ++c) ex[c] *= inv_L;
    T a1[3], u1[3], a2[3], u2[3];
    detail::frame_axes(Q[o1 + 3], Q[o1], Q[o1 + 1], Q[o1 + 2], r1w[k], r1x[k], r1y[k], r1z[k], a1, u1);
    detail::frame_axes(Q[o2 + 3], Q[o2], Q[o2 + 1], Q[o2 + 2], r2w[k], r2x[k], r2y[k], r2z[k], a2, u2);
    T v1[3], v2[3];
    const T n1 = sqrt(detail::transport_select(a1, u1, ex, v1));
    const T n2 = sqrt(detail::transport_select(a2, u2, ex, v2));
    const T inv_n12 = T(1) / (n1 * n2);  // 1/n1 and 1/n2 from one division
    const T inv_n1 = n2 * inv_n12, inv_n2 = n1 * inv_n12;
    for (int c = 0; c < 3; ++c) v1[c] *= inv_n1, v2[c] *= inv_n2;
    const T cos_t = v1[0] * v2[0] + v1[1] * v2[1] + v1[2] * v2[2];
    const T cx = v1[1] * v2[2] - v1[2] * v2[1], cy = v1[2] * v2[0] - v1[0] * v2[2],
            cz = v1[0] * v2[1] - v1[1] * v2[0];
    const T sin_t = ex[0] * cx + ex[1] * cy + ex[2] * cz;
    const T theta_t = detail::branch_free_atan2(sin_t, cos_t);
    // Bisector e_y (see deformation()): v1 + v2, or +-e_x x (v1 - v2).
    const T dv[3] = {v1[0] - v2[0], v1[1] - v2[1], v1[2] - v2[2]};
    // The sign of theta_t read from its arguments, so that the frame does not
    // wait for the atan2 (a long dependency chain): theta_t < 0 exactly when
    // sin_t < 0, or sin_t = -0 with cos_t < 0 (atan2(-0, x < 0) = -pi).
    const bool sin_negative = detail::bit_cast_value<typename detail::float_bits<T>::integer>(sin_t) < 0;
    const bool theta_negative = (sin_t < T(0)) | (sin_negative & (cos_t < T(0)));
    const T sg = theta_negative ? T(-1) : T(1);
    const bool near = cos_t >= T(0);
    const T sum[3] = {v1[0] + v2[0], v1[1] + v2[1], v1[2] + v2[2]};
    const T turned[3] = {sg * (ex[1] * dv[2] - ex[2] * dv[1]), sg * (ex[2] * dv[0] - ex[0] * dv[2]),
                         sg * (ex[0] * dv[1] - ex[1] * dv[0])};
    T ey[3] = {near ? sum[0] : turned[0], near ? sum[1] : turned[1], near ? sum[2] : turned[2]};
    const T inv_y = T(1) / sqrt(ey[0] * ey[0] + ey[1] * ey[1] + ey[2] * ey[2]);
    for (int c = 0; c < 3; ++c) ey[c] *= inv_y;
    const T ez[3] = {ex[1] * ey[2] - ex[2] * ey[1], ex[2] * ey[0] - ex[0] * ey[2],
                     ex[0] * ey[1] - ex[1] * ey[0]};
    T ty1, tz1, sy1, sz1, ty2, tz2, sy2, sz2;
    detail::tilt_select(a1[0], a1[1], a1[2], ex, ey, ez, ty1, tz1, sy1, sz1);
    detail::tilt_select(a2[0], a2[1], a2[2], ex, ey, ez, ty2, tz2, sy2, sz2);
    const T elongation = L - L0a[k];

    // ---- undamaged forces (local_forces()) ----
    const T EI2 = EI2_L0[k];
    const T N0 = EA_L0[k] * elongation;
    const T Mz1 = EI2 * (T(2) * tz1 + tz2), Mz2 = EI2 * (tz1 + T(2) * tz2);
    const T My1 = EI2 * (T(2) * ty1 + ty2), My2 = EI2 * (ty1 + T(2) * ty2);
    const T Fy0 = (Mz1 + Mz2) * inv_L, Fz0 = (My1 + My2) * inv_L;
    const T Mx0 = GJ_L0[k] * theta_t;

    T s_N = T(1), s_t = T(1), N_add = T(0);  // N = s_N N0 + N_add; the rest times s_t
    if constexpr (Model::damage) {
      // ---- pseudo modes, mixed mode (eq 8-12) ----
      T delta_sb(0), th(0);
      if constexpr (Model::mode_II) {
        end_slopes<T> sl;
        sl.a_y = sy1, sl.b_y = sy2, sl.a_z = sz1, sl.b_z = sz2;
        delta_sb = curvilinear_excess<typename Model::curvilinear_rule>(L, sl);
      }
      if constexpr (Model::torsion) th = theta_t;
      const T shear_force = abs(Fy0) + abs(Fz0);
      const T bending_force = T(0.5) * (abs(My1) + abs(My2) + abs(Mz1) + abs(Mz2)) * inv_L;
      pseudo_mode_constants<T> c;
      c.K_I = K_I[k], c.K_shear = K_shear[k], c.K_bending = K_bending[k];
      c.K_torsion = K_torsion[k], c.delta_e_I = de_I[k], c.delta_e_II = de_II[k];
      c.G_f_I = G_I[k], c.G_f_II = G_II[k], c.radius = radius[k];
      const pseudo_mode_openings<T> o =
          pseudo_modes(c, elongation, delta_sb, th, shear_force, bending_force);
      const mixed_mode_state<T> m = mixed_mode(c, o);

      // ---- damage (eq 2-4; update_damage()) ----
      // softening_length() is lambda = N / P, N = G~f - K~ de~^2 / 2 > 0 (no
      // snap-back), P = K~ de~ > 0: the cut-off excess >= lambda ln(100) and the
      // law (de~ / open) exp(-excess / lambda) are written with one division,
      // R = 1 / (open N), instead of three.
      const T P = m.stiffness * m.elastic_limit;
      const T N_soft = m.fracture_energy - T(0.5) * P * m.elastic_limit;
      const T excess_raw = m.opening - m.elastic_limit;
      const T excess = excess_raw > T(0) ? excess_raw : T(0);
      const bool was_broken = broken_a[k] != T(0);
      const bool cut = excess * P >= N_soft * detail::ln_100<T>();
      const T open = m.opening > m.elastic_limit ? m.opening : m.elastic_limit;
      const T R = T(1) / (open * N_soft);
      // (open R) = 1 / N: no overflow of excess P open for huge openings.  Below
      // the elastic limit the fraction is exactly 1 (de~ N R may round below 1).
      const T softened = (m.elastic_limit * N_soft) * R * detail::branch_free_exp(T(-(excess * P) * (open * R)));
      const T law = excess > T(0) ? softened : T(1);
      bool now_broken;
      T fraction;
      if constexpr (Model::damage_factor) {
        // update_damage(previous, m, F): D = F D_law; breaks only with F = 1.
        const T F = F_D[k], cut_law = cut ? T(0) : law;
        now_broken = was_broken | (cut & (F >= T(1)));
        fraction = (T(1) - F) + F * cut_law;
      } else {
        now_broken = was_broken | cut;
        fraction = law;
      }
      const T omd_before = omd_a[k];
      const T omd = now_broken ? T(0) : (fraction < omd_before ? fraction : omd_before);
      omd_a[k] = omd;
      broken_a[k] = now_broken ? T(1) : T(0);
      // Dissipated energy: dD times the undamaged energy split (elastic_energy_split()).
      const T dD = omd_before - omd;
      const T qz = tz1 * tz1 + tz1 * tz2 + tz2 * tz2, qy = ty1 * ty1 + ty1 * ty2 + ty2 * ty2;
      const T axial = T(0.5) * EA_L0[k] * elongation * elongation;
      const T transverse = EI2 * (qy + qz) + T(0.5) * GJ_L0[k] * theta_t * theta_t;
      dis_I[k] += dD * axial;
      dis_II[k] += dD * transverse;

      // ---- degraded forces (eq 1) and closure (eq 13-14) ----
      s_N = omd;
      s_t = omd;
      if constexpr (Model::smooth_closure) {
        // closure(): the Voronoi-face spring, and the transverse restore engaged
        // over the closing depth closure_depth_factor delta_e_I with its axial
        // reaction (conservative).
        const T depth = L0a[k] - L;
        const bool compressed = depth > T(0);
        const T D = T(1) - omd;
        const T inv_dc = T(1) / (T(closure_depth_factor) * de_I[k]);
        const T g_raw = depth * inv_dc;
        const T g = compressed ? (g_raw < T(1) ? g_raw : T(1)) : T(0);
        const bool ramp = compressed & (g_raw < T(1)) & !now_broken;
        const T pushed = D * K_cl[k] * elongation, engage = D * transverse * inv_dc;
        N_add = (compressed ? pushed : T(0)) - (ramp ? engage : T(0));
        s_t = omd + (now_broken ? T(0) : D * g);
      } else if constexpr (Model::closure) {
        // closure() with the paper's switch: the restore D as soon as L < L0.
        const bool compressed = L < L0a[k];
        const T D = T(1) - omd;
        const T pushed = D * K_cl[k] * elongation;
        N_add = compressed ? pushed : T(0);
        s_t = omd + ((compressed & !now_broken) ? D : T(0));
      }
    }
    const T N = s_N * N0 + N_add, Fy = s_t * Fy0, Fz = s_t * Fz0, Mx = s_t * Mx0;
    // ---- world loads (to_world()) ----
    fx[k] = N * ex[0] - Fy * ey[0] + Fz * ez[0];
    fy[k] = N * ex[1] - Fy * ey[1] + Fz * ez[1];
    fz[k] = N * ex[2] - Fy * ey[2] + Fz * ez[2];
    const T a = s_t * My1, bz = s_t * Mz1, c2 = s_t * My2, d2 = s_t * Mz2;
    m1x[k] = Mx * ex[0] - a * ey[0] - bz * ez[0];
    m1y[k] = Mx * ex[1] - a * ey[1] - bz * ez[1];
    m1z[k] = Mx * ex[2] - a * ey[2] - bz * ez[2];
    m2x[k] = -Mx * ex[0] - c2 * ey[0] - d2 * ez[0];
    m2y[k] = -Mx * ex[1] - c2 * ey[1] - d2 * ez[1];
    m2z[k] = -Mx * ex[2] - c2 * ey[2] - d2 * ez[2];
  }
}

}  // namespace dbm
