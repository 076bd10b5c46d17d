// dbm — update_beams: the per-beam DBM update over many beams at once, on a
// structure of arrays.  It is the kernel of beam_kernel.hpp (beam_step) in a
// loop (load, kernel, store), which the compiler vectorises: the kernel has no
// branch, and its atan2 and exp are branch-free for float and double.  Same
// function as update_beam() for one beam, so the two give the same bits
// (tests/unit/test_beam_kernel.cpp).
//
// Use it when the host stores its beams in bulk and calls one loop per step
// (dbm::lattice::integrator does); use update_beam() for one beam at a time.
// Vectorisation needs -fno-math-errno (else sqrt keeps a scalar errno branch)
// and -fno-trapping-math (else GCC 12 does not if-convert the loop's selects and
// comparisons), plus a vector instruction set; without them the loop runs
// scalar, with the same results (docs/performance.md).
#pragma once

#include <dbm/beam_kernel.hpp>

#include <cstddef>
#include <type_traits>
#include <vector>

namespace dbm {

/// Everything update_beams() reads and writes per beam: one array per field of
/// the field list (beam_kernel.hpp), plus the element indices.
template <class T>
struct beam_arrays {
  std::vector<int> i, j;  ///< element indices
#define DBM_DETAIL_ARRAY(name) std::vector<T> name;
  DBM_BEAM_CONSTANT_FIELDS(DBM_DETAIL_ARRAY)
  DBM_BEAM_STATE_FIELDS(DBM_DETAIL_ARRAY)
#undef DBM_DETAIL_ARRAY

  std::size_t size() const { return i.size(); }

  /// f(name, array) for every array of the field list (constants, then state).
  template <class F>
  void for_each_array(F&& f) {
#define DBM_DETAIL_VISIT(name) f(#name, name);
    DBM_BEAM_CONSTANT_FIELDS(DBM_DETAIL_VISIT)
    DBM_BEAM_STATE_FIELDS(DBM_DETAIL_VISIT)
#undef DBM_DETAIL_VISIT
  }
  template <class F>
  void for_each_array(F&& f) const {
    const_cast<beam_arrays*>(this)->for_each_array([&](const char* n, const std::vector<T>& v) { f(n, v); });
  }
  /// f(name, array) for the state arrays only.
  template <class F>
  void for_each_state_array(F&& f) {
#define DBM_DETAIL_VISIT(name) f(#name, name);
    DBM_BEAM_STATE_FIELDS(DBM_DETAIL_VISIT)
#undef DBM_DETAIL_VISIT
  }
  template <class F>
  void for_each_state_array(F&& f) const {
    const_cast<beam_arrays*>(this)->for_each_state_array([&](const char* n, const std::vector<T>& v) { f(n, v); });
  }

  /// Removes every beam (keeps the capacity).
  void clear() {
    i.clear(), j.clear();
    for_each_array([](const char*, std::vector<T>& v) { v.clear(); });
  }

  void reserve(std::size_t n) {
    i.reserve(n), j.reserve(n);
    for_each_array([n](const char*, std::vector<T>& v) { v.reserve(n); });
  }

  /// Appends a beam set up by make_damaging_beam().
  void push_back(const damaging_beam<T>& b) { push_back(b.bond.i, b.bond.j, kernel_constants(b), kernel_state(b)); }
  void push_back(int bi, int bj, const beam_constants<T>& c, const beam_state<T>& s) {
    i.push_back(bi), j.push_back(bj);
#define DBM_DETAIL_PUSH(name) name.push_back(c.name);
    DBM_BEAM_CONSTANT_FIELDS(DBM_DETAIL_PUSH)
#undef DBM_DETAIL_PUSH
#define DBM_DETAIL_PUSH(name) name.push_back(s.name);
    DBM_BEAM_STATE_FIELDS(DBM_DETAIL_PUSH)
#undef DBM_DETAIL_PUSH
  }

  /// Beam k's constants and state.
  DBM_INLINE beam_constants<T> constants(std::size_t k) const {
    beam_constants<T> c;
#define DBM_DETAIL_GET(name) c.name = name[k];
    DBM_BEAM_CONSTANT_FIELDS(DBM_DETAIL_GET)
#undef DBM_DETAIL_GET
    return c;
  }
  DBM_INLINE beam_state<T> state(std::size_t k) const {
    beam_state<T> s;
#define DBM_DETAIL_GET(name) s.name = name[k];
    DBM_BEAM_STATE_FIELDS(DBM_DETAIL_GET)
#undef DBM_DETAIL_GET
    return s;
  }
  void set_state(std::size_t k, const beam_state<T>& s) {
#define DBM_DETAIL_SET(name) name[k] = s.name;
    DBM_BEAM_STATE_FIELDS(DBM_DETAIL_SET)
#undef DBM_DETAIL_SET
  }

  /// Copies beam k's state (damage, dissipated energies) into b.
  void get_state(std::size_t k, damaging_beam<T>& b) const { set_kernel_state(b, state(k)); }
  /// Sets beam k's state from b.
  void set_state(std::size_t k, const damaging_beam<T>& b) { set_state(k, kernel_state(b)); }

  /// Bytes per beam of these arrays (memory; a step without
  /// effect::damage_factor does not touch damage_factor, one T of them, nor
  /// without the default closure its onset state, nor without effect::friction
  /// its constant and three state values).
  static constexpr std::size_t bytes_per_beam() {
    return 2 * sizeof(int) + (beam_constants<T>::count + beam_state<T>::count) * sizeof(T);
  }
};

/// update_beams() output: the beam's force on element 1 (on element 2 it is
/// the opposite) and its moments on each end, world frame, one array per
/// component.
template <class T>
struct beam_load_arrays {
  std::vector<T> fx, fy, fz, m1x, m1y, m1z, m2x, m2y, m2z;
  /// f(array) for each of the nine arrays.
  template <class F>
  void for_each_array(F&& f) {
    for (std::vector<T>* v : {&fx, &fy, &fz, &m1x, &m1y, &m1z, &m2x, &m2y, &m2z}) f(*v);
  }
  void resize(std::size_t n) {
    for_each_array([n](std::vector<T>& v) { v.resize(n); });
  }
  std::size_t size() const { return fx.size(); }
  static constexpr std::size_t bytes_per_beam() { return 9 * sizeof(T); }
};


/// How update_beams runs its loop over beams (both run the one kernel):
///  - fused_loop: one loop, beam_step per beam (every stage in one body);
///  - staged_loop<B>: per block of B beams, one loop per stage and part of a
///    stage (stage 1's two halves; the openings, the mixed mode and the law of
///    stages 3-4; world loads), what one loop passes the next kept in block
///    arrays: fewer values live at once in each loop, hence fewer spills.
/// Both give the same bits compiled without contraction of a * b + c into
/// FMAs; with it (GCC's default) they round differently where the compiler
/// contracts across a stage's boundary, at the last bit.  The staged loop is
/// the faster with damage on both widths (docs/performance.md), hence
/// default_loop on both.
struct fused_loop {};
/// Skip > 0: the damage stage is skipped, at run time, for every run of Skip
/// consecutive beams of a block that are all undamaged, free of closure
/// contact and far below their elastic limit (detail::far_below_elastic_limit, 3/8 of each
/// pure-mode limit), which get detail::undamaged_open_stage instead: the same
/// bits (tested), less work where a scene is mostly elastic; for the models of
/// detail::skippable_damage_stage (the others run every stage).
template <std::size_t Block, std::size_t Skip = 0>
struct staged_loop {
  static constexpr std::size_t block = Block;
  static constexpr std::size_t skip = Skip;
};
// A program may choose its own, e.g. -DDBM_DEFAULT_LOOP=dbm::fused_loop to
// reproduce results computed with the fused loop to the last bit.  Set it for
// every translation unit of the program alike (the integrator's inline
// functions depend on it).
#if defined(DBM_DEFAULT_LOOP)
using default_loop = DBM_DEFAULT_LOOP;
#else
using default_loop = staged_loop<128>;
#endif

namespace detail {

// The kinematics a later stage reads, as block arrays (name, member of
// beam_kinematics), by the half of stage 1 that writes them.
#define DBM_DETAIL_FRAME_FIELDS(X)                                                            \
  X(L, L) X(inv_L, inv_L) X(elongation, elongation)                                           \
  X(ex0, ex[0]) X(ex1, ex[1]) X(ex2, ex[2]) X(ey0, ey[0]) X(ey1, ey[1]) X(ey2, ey[2])         \
  X(ez0, ez[0]) X(ez1, ez[1]) X(ez2, ez[2]) X(theta_t, theta_t)
#define DBM_DETAIL_TILT_FIELDS(X)                                                             \
  X(theta_y1, theta_y1) X(theta_z1, theta_z1) X(theta_y2, theta_y2) X(theta_z2, theta_z2)     \
  X(a_y, slopes.a_y) X(b_y, slopes.b_y) X(a_z, slopes.a_z) X(b_z, slopes.b_z)
#define DBM_DETAIL_KINEMATICS_FIELDS(X) DBM_DETAIL_FRAME_FIELDS(X) DBM_DETAIL_TILT_FIELDS(X)

/// The values the stages of staged_loop pass each other, for a block of B
/// beams: the kinematics, and what passes between the parts of a stage.
template <class T, std::size_t B>
struct kinematics_block {
#define DBM_DETAIL_DECLARE(name, member) T name[B];
  DBM_DETAIL_KINEMATICS_FIELDS(DBM_DETAIL_DECLARE)
#undef DBM_DETAIL_DECLARE
  T s_N[B], s_t[B], N_add[B], w_c[B];
  T F_t_y[B], F_t_z[B];  // effect::friction only
  T a1_0[B], a1_1[B], a1_2[B], a2_0[B], a2_1[B], a2_2[B];  // the end axes, between the halves of stage 1
#define DBM_DETAIL_STORE(name, member) name[i] = k.member;
#define DBM_DETAIL_LOAD(name, member) k.member = name[i];
  DBM_INLINE void store_frame(std::size_t i, const beam_kinematics<T>& k, const T* a1, const T* a2) {
    DBM_DETAIL_FRAME_FIELDS(DBM_DETAIL_STORE)
    a1_0[i] = a1[0], a1_1[i] = a1[1], a1_2[i] = a1[2], a2_0[i] = a2[0], a2_1[i] = a2[1], a2_2[i] = a2[2];
  }
  DBM_INLINE void load_frame(std::size_t i, beam_kinematics<T>& k, T* a1, T* a2) const {
    DBM_DETAIL_FRAME_FIELDS(DBM_DETAIL_LOAD)
    a1[0] = a1_0[i], a1[1] = a1_1[i], a1[2] = a1_2[i], a2[0] = a2_0[i], a2[1] = a2_1[i], a2[2] = a2_2[i];
  }
  DBM_INLINE void store_tilts(std::size_t i, const beam_kinematics<T>& k) { DBM_DETAIL_TILT_FIELDS(DBM_DETAIL_STORE) }
#undef DBM_DETAIL_LOAD
#undef DBM_DETAIL_STORE
  // The openings, between openings_stage and mixed_stage (all of pseudo_mode_openings).
  T o_I[B], o_sb[B], o_t[B], o_II[B], o_K_II[B];
  DBM_INLINE void store_openings(std::size_t i, const pseudo_mode_openings<T>& o) {
    o_I[i] = o.opening_I, o_sb[i] = o.delta_sb, o_t[i] = o.delta_t, o_II[i] = o.opening_II, o_K_II[i] = o.K_II;
  }
  DBM_INLINE pseudo_mode_openings<T> load_openings(std::size_t i) const {
    return pseudo_mode_openings<T>{o_I[i], o_sb[i], o_t[i], o_II[i], o_K_II[i]};
  }
  // The mixed mode, between mixed_stage and law_stage (all of mixed_mode_state).
  T m_opening[B], m_stiffness[B], m_elastic_limit[B], m_energy[B], m_energy_I[B], m_energy_II[B];
  DBM_INLINE void store_mixed(std::size_t i, const mixed_mode_state<T>& m) {
    m_opening[i] = m.opening, m_stiffness[i] = m.stiffness, m_elastic_limit[i] = m.elastic_limit;
    m_energy[i] = m.fracture_energy, m_energy_I[i] = m.fracture_energy_I, m_energy_II[i] = m.fracture_energy_II;
  }
  DBM_INLINE mixed_mode_state<T> load_mixed(std::size_t i) const {
    return mixed_mode_state<T>{m_opening[i], m_stiffness[i], m_elastic_limit[i],
                               m_energy[i],  m_energy_I[i],  m_energy_II[i]};
  }
  DBM_INLINE beam_kinematics<T> load(std::size_t i) const {
    beam_kinematics<T> k;
#define DBM_DETAIL_LOAD(name, member) k.member = name[i];
    DBM_DETAIL_KINEMATICS_FIELDS(DBM_DETAIL_LOAD)
#undef DBM_DETAIL_LOAD
    return k;
  }
};

}  // namespace detail

/// The order of a host's quaternion coefficients.
enum class quaternion_order {
  xyzw,  ///< x, y, z, w: Eigen's coefficient order
  wxyz   ///< w, x, y, z: LAMMPS and most DEM codes
};

/// Where update_beams reads the element states, in the host's own arrays:
/// element e's position at position[position_stride e + 0, 1, 2] and its unit
/// quaternion at orientation[orientation_stride e + 0 .. 3], in `order`.  P may
/// be wider than the beams' scalar T (double positions, float beams): the chord
/// x2 - x1 is then formed in P and rounded to T once, so that float beams keep
/// the elongation's digits wherever the elements are (a float position 10 m
/// from the origin is rounded to 1e-6 m, above the elastic-limit elongation of
/// a millimetre beam).
template <class P>
struct element_arrays {
  const P* position;
  const P* orientation;
  int position_stride = 3;
  int orientation_stride = 4;
  quaternion_order order = quaternion_order::xyzw;
};

namespace detail {
/// How many runs of beams a staged_loop<B, W> skipped the damage stage of,
/// and how many it looked at (update_beams_over's optional count).
struct skip_count {
  std::size_t skipped = 0, runs = 0;
};

// The loops below have no branch and vectorise; the element states are read
// by index (gathers where the instruction set has them: faster than copying
// them into contiguous lanes first, docs/performance.md).  Iterations are
// independent (each writes only its beam's entries); the compilers cannot
// prove it through the many arrays, hence the pragma.
#if defined(__clang__)
#define DBM_DETAIL_INDEPENDENT _Pragma("clang loop vectorize(assume_safety)")
#elif defined(__GNUC__)
#define DBM_DETAIL_INDEPENDENT _Pragma("GCC ivdep")
#else
#define DBM_DETAIL_INDEPENDENT
#endif
#define DBM_DETAIL_LOAD_CONSTANTS(k)                  \
  beam_constants<T> c;                                \
  DBM_BEAM_CONSTANT_FIELDS(DBM_DETAIL_LOAD_CONSTANT)  \
  (void)c
#define DBM_DETAIL_LOAD_CONSTANT(name) c.name = p_##name[k];
#define DBM_DETAIL_LOAD_STATE(name) s.name = p_##name[k];
#define DBM_DETAIL_STORE_STATE(name) p_##name[k] = s.name;
#define DBM_DETAIL_LOAD_BEAM_STATE \
  beam_state<T> s;                 \
  DBM_BEAM_STATE_FIELDS(DBM_DETAIL_LOAD_STATE)
// The element states gathered by int index (base + 32-bit index: what a
// gather instruction takes; pointer arithmetic on the index would not be one).
// With wider element states (P) the chord is formed in P: x1 = 0, x2 = x2 - x1.
#define DBM_DETAIL_GATHER_ELEMENTS(k)                                                                  \
  const int p1 = ps * bi[k], p2 = ps * bj[k], o1 = os * bi[k] + qx, o2 = os * bj[k] + qx;              \
  const int w1 = os * bi[k] + qw, w2 = os * bj[k] + qw;                                                \
  T x1[3], x2[3];                                                                                      \
  DBM_UNROLL for (int c_ = 0; c_ < 3; ++c_) {                                                          \
    if constexpr (std::is_same_v<P, T>) {                                                              \
      x1[c_] = position[p1 + c_], x2[c_] = position[p2 + c_];                                          \
    } else {                                                                                           \
      x1[c_] = T(0), x2[c_] = T(position[p2 + c_] - position[p1 + c_]);                                \
    }                                                                                                  \
  }                                                                                                    \
  const T q1[4] = {T(orientation[o1]), T(orientation[o1 + 1]), T(orientation[o1 + 2]), T(orientation[w1])}; \
  const T q2[4] = {T(orientation[o2]), T(orientation[o2 + 1]), T(orientation[o2 + 2]), T(orientation[w2])}
#define DBM_DETAIL_STORE_LOADS(k, r)                                            \
  fx[k] = r.force_1[0], fy[k] = r.force_1[1], fz[k] = r.force_1[2];             \
  m1x[k] = r.moment_1[0], m1y[k] = r.moment_1[1], m1z[k] = r.moment_1[2];       \
  m2x[k] = r.moment_2[0], m2y[k] = r.moment_2[1], m2z[k] = r.moment_2[2]

// The restrict pointers of b's constants and state, and of the element states
// (what the macros above read).  Every array through a pointer of its own: no
// store can alias a load, which the vectoriser must know.
#define DBM_DETAIL_POINTER(name) T* __restrict p_##name = b.name.data();
#define DBM_DETAIL_CONSTANT_POINTERS DBM_BEAM_CONSTANT_FIELDS(DBM_DETAIL_POINTER)
#define DBM_DETAIL_STATE_POINTERS DBM_BEAM_STATE_FIELDS(DBM_DETAIL_POINTER)
#define DBM_DETAIL_ELEMENT_POINTERS                                                         \
  const P* __restrict position = e.position;                                                \
  const P* __restrict orientation = e.orientation;                                          \
  const int ps = Packed ? 3 : e.position_stride, os = Packed ? 4 : e.orientation_stride;    \
  const bool xyzw = Packed || e.order == quaternion_order::xyzw;                            \
  const int qx = xyzw ? 0 : 1, qw = xyzw ? 3 : 0;                                           \
  const int* __restrict bi = b.i.data();                                                    \
  const int* __restrict bj = b.j.data()

/// staged_loop's first loop, the frame half of stage 1 (kinematics_frame) over
/// beams [first, first + n), into blk.  A function of its own, not scheduled
/// (DBM_SCHEDULED_LOOP): its body holds eight beams' chains on AVX2 (the int
/// indices set the width), and scheduled it spills more than it gains.
template <bool Packed, class T, class P, std::size_t B>
DBM_UNSCHEDULED_LOOP void frame_loop(beam_arrays<T>& b, std::size_t first, std::size_t n, const element_arrays<P>& e,
                                     kinematics_block<T, B>& blk) {
  DBM_DETAIL_CONSTANT_POINTERS
  DBM_DETAIL_ELEMENT_POINTERS;
  DBM_DETAIL_INDEPENDENT
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = first + i;
    DBM_DETAIL_LOAD_CONSTANTS(k);
    DBM_DETAIL_GATHER_ELEMENTS(k);
    beam_kinematics<T> kin;
    T a1[3], a2[3];
    detail::kinematics_frame_of(c, x1, q1, x2, q2, kin, a1, a2);
    blk.store_frame(i, kin, a1, a2);
  }
}

// The restrict pointers of the output loads (what DBM_DETAIL_STORE_LOADS writes).
#define DBM_DETAIL_LOAD_POINTERS                                                                          \
  T *__restrict fx = out.fx.data(), *__restrict fy = out.fy.data(), *__restrict fz = out.fz.data();       \
  T *__restrict m1x = out.m1x.data(), *__restrict m1y = out.m1y.data(), *__restrict m1z = out.m1z.data(); \
  T *__restrict m2x = out.m2x.data(), *__restrict m2y = out.m2y.data(), *__restrict m2z = out.m2z.data()

/// fused_loop: beams [begin, end), beam_step per beam.  Not scheduled
/// (DBM_SCHEDULED_LOOP): on AVX-512, its default, scheduling made it 3% slower.
template <class Model, bool Packed, class T, class P>
DBM_UNSCHEDULED_LOOP void fused_loop_over(beam_arrays<T>& b, std::size_t begin, std::size_t end,
                                          const element_arrays<P>& e, beam_load_arrays<T>& out) {
  DBM_DETAIL_CONSTANT_POINTERS
  DBM_DETAIL_STATE_POINTERS
  DBM_DETAIL_ELEMENT_POINTERS;
  DBM_DETAIL_LOAD_POINTERS;
  DBM_DETAIL_INDEPENDENT
  for (std::size_t k = begin; k < end; ++k) {
    DBM_DETAIL_LOAD_CONSTANTS(k);
    DBM_DETAIL_LOAD_BEAM_STATE;
    DBM_DETAIL_GATHER_ELEMENTS(k);
    const beam_step_result<T> r = beam_step<Model>(c, s, x1, q1, x2, q2);
    // Only what the model writes is stored (a store of an unchanged value
    // still costs its memory traffic).
    DBM_BEAM_WRITTEN_STATE_FIELDS(Model, DBM_DETAIL_STORE_STATE)
    DBM_DETAIL_STORE_LOADS(k, r);
  }
}

/// staged_loop<B, W>: beams [begin, end), beam_step's stages one loop each over
/// a block of B beams.  Scheduled (DBM_SCHEDULED_LOOP) but for the frame loop.
template <class Model, class Loop, bool Packed, class T, class P>
DBM_SCHEDULED_LOOP void staged_loop_over(beam_arrays<T>& b, std::size_t begin, std::size_t end,
                                         const element_arrays<P>& e, beam_load_arrays<T>& out, skip_count* count) {
  DBM_DETAIL_CONSTANT_POINTERS
  DBM_DETAIL_STATE_POINTERS
  DBM_DETAIL_LOAD_POINTERS;  // (the element states: frame_loop)
  // beam_step's stages, one loop each over a block.
  constexpr std::size_t B = Loop::block;
  detail::kinematics_block<T, B> blk;
  for (std::size_t first = begin; first < end; first += B) {
    const std::size_t n = end - first < B ? end - first : B;
    // Stage 1 in its two halves (kinematics_frame, kinematics_tilts), a loop each.
    frame_loop<Packed>(b, first, n, e, blk);
    DBM_DETAIL_INDEPENDENT
    for (std::size_t i = 0; i < n; ++i) {
      beam_kinematics<T> kin;
      T a1[3], a2[3];
      blk.load_frame(i, kin, a1, a2);
      detail::kinematics_tilts(a1, a2, kin);
      blk.store_tilts(i, kin);
    }
    if constexpr (Model::damage) {
      // Runs of W beams (the whole block when the loop or the model does not skip).
      constexpr std::size_t W = detail::skippable_damage_stage<Model> ? Loop::skip : 0;
      for (std::size_t r0 = 0; r0 < n; r0 += W > 0 ? W : n) {
        const std::size_t r1 = W > 0 && r0 + W < n ? r0 + W : n;
        bool skip = false;
        if constexpr (W > 0) {
          int far = 0;
          DBM_DETAIL_INDEPENDENT
          for (std::size_t i = r0; i < r1; ++i) {
            const std::size_t k = first + i;
            DBM_DETAIL_LOAD_CONSTANTS(k);
            DBM_DETAIL_LOAD_BEAM_STATE;
            far += int(detail::far_below_elastic_limit<Model>(c, s, blk.load(i)));
          }
          skip = far == int(r1 - r0);
          if (count) count->skipped += skip, ++count->runs;
        }
        if (skip) {
          if constexpr (W > 0) {
            DBM_DETAIL_INDEPENDENT
            for (std::size_t i = r0; i < r1; ++i) {
              const std::size_t k = first + i;
              DBM_DETAIL_LOAD_BEAM_STATE;
              const load_factors<T> g = detail::undamaged_open_stage<Model>(s, blk.load(i));
              // An undamaged beam far from its limits keeps its damage state
              // (no friction model is skipped: skippable_damage_stage): the onset alone changes.
              if constexpr (Model::onset_closure) {
                DBM_BEAM_ONSET_STATE_FIELDS(DBM_DETAIL_STORE_STATE)
              }
              blk.s_N[i] = g.s_N, blk.s_t[i] = g.s_t, blk.N_add[i] = g.N_add, blk.w_c[i] = g.w_c;
            }
          }
          continue;
        }
        // damage_stage in its three parts (openings_stage, mixed_stage,
        // law_stage), a loop each.
        DBM_DETAIL_INDEPENDENT
        for (std::size_t i = r0; i < r1; ++i) {
          const std::size_t k = first + i;
          DBM_DETAIL_LOAD_CONSTANTS(k);
          beam_step_result<T> r;
          detail::openings_stage<Model>(c, blk.load(i), r);
          blk.store_openings(i, r.openings);
        }
        DBM_DETAIL_INDEPENDENT
        for (std::size_t i = r0; i < r1; ++i) {
          const std::size_t k = first + i;
          DBM_DETAIL_LOAD_CONSTANTS(k);
          beam_step_result<T> r;
          r.openings = blk.load_openings(i);
          detail::mixed_stage<Model>(c, r);
          blk.store_mixed(i, r.mixed);
        }
        DBM_DETAIL_INDEPENDENT
        for (std::size_t i = r0; i < r1; ++i) {
          const std::size_t k = first + i;
          DBM_DETAIL_LOAD_CONSTANTS(k);
          DBM_DETAIL_LOAD_BEAM_STATE;
          beam_step_result<T> r;
          r.mixed = blk.load_mixed(i);
          // (The closure in a loop of its own measured no faster: docs/performance.md.)
          const load_factors<T> g = detail::law_stage<Model>(c, s, blk.load(i), r);
          DBM_BEAM_WRITTEN_STATE_FIELDS(Model, DBM_DETAIL_STORE_STATE)
          blk.s_N[i] = g.s_N, blk.s_t[i] = g.s_t, blk.N_add[i] = g.N_add, blk.w_c[i] = g.w_c;
          if constexpr (Model::friction) blk.F_t_y[i] = g.F_t_y, blk.F_t_z[i] = g.F_t_z;
        }
      }
    }
    DBM_DETAIL_INDEPENDENT
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t k = first + i;
      DBM_DETAIL_LOAD_CONSTANTS(k);
      load_factors<T> g;
      if constexpr (Model::damage) g = load_factors<T>{blk.s_N[i], blk.s_t[i], blk.N_add[i], blk.w_c[i]};
      if constexpr (Model::friction) g.F_t_y = blk.F_t_y[i], g.F_t_z = blk.F_t_z[i];
      DBM_DETAIL_LOAD_BEAM_STATE;  // the onset state, read by the default closure only
      beam_step_result<T> r;
      detail::loads_stage<Model>(c, s, blk.load(i), g, r.force_1, r.moment_1, r.moment_2);
      DBM_DETAIL_STORE_LOADS(k, r);
    }
  }
}

/// update_beams' body; Packed: the layout of the packed overload as constants
/// (3 and 4 scalars per element, x, y, z, w), which the gathers then fold in:
/// runtime strides cost the AVX2 loop about 10% (docs/performance.md).
template <class Model, class Loop, bool Packed, class T, class P>
void update_beams_over(beam_arrays<T>& b, std::size_t begin, std::size_t end, const element_arrays<P>& e,
                       beam_load_arrays<T>& out, skip_count* count = nullptr) {
  DBM_ASSERT(end <= b.size() && begin <= end && out.size() >= b.size());
  static_assert(sizeof(P) >= sizeof(T), "update_beams: element states narrower than the beams' scalar");
  if constexpr (std::is_same_v<Loop, fused_loop>) {
    (void)count;
    fused_loop_over<Model, Packed>(b, begin, end, e, out);
  } else {
    staged_loop_over<Model, Loop, Packed>(b, begin, end, e, out, count);
  }
}
#undef DBM_DETAIL_STORE_LOADS
#undef DBM_DETAIL_GATHER_ELEMENTS
#undef DBM_DETAIL_LOAD_BEAM_STATE
#undef DBM_DETAIL_STORE_STATE
#undef DBM_DETAIL_LOAD_STATE
#undef DBM_DETAIL_LOAD_CONSTANT
#undef DBM_DETAIL_LOAD_CONSTANTS
#undef DBM_DETAIL_LOAD_POINTERS
#undef DBM_DETAIL_ELEMENT_POINTERS
#undef DBM_DETAIL_STATE_POINTERS
#undef DBM_DETAIL_CONSTANT_POINTERS
#undef DBM_DETAIL_POINTER
#undef DBM_DETAIL_INDEPENDENT
}  // namespace detail

/// The per-beam update of paper 2.5 (beam_step) for beams [begin, end) of b:
/// loads into out (sized for b), damage state of b advanced, element states
/// read from e (element_arrays).  Loop: fused_loop or staged_loop<B>
/// (default_loop), the same bits.  Preconditions as update_beam(): unit
/// quaternions, distinct positions; out sized for b (checked in debug builds).
template <class Model = model<>, class Loop = default_loop, class T, class P>
void update_beams(beam_arrays<T>& b, std::size_t begin, std::size_t end, const element_arrays<P>& e,
                  beam_load_arrays<T>& out) {
  detail::update_beams_over<Model, Loop, false>(b, begin, end, e, out);
}

/// update_beams over packed arrays: position x, y, z of each element (3 values
/// per element), orientation x, y, z, w of each element's unit quaternion
/// (Eigen's coefficient order, 4 values per element), in P, the beams' T or
/// wider (element_arrays: the chord formed in P).
template <class Model = model<>, class Loop = default_loop, class T, class P>
void update_beams(beam_arrays<T>& b, std::size_t begin, std::size_t end, const P* position,
                  const P* orientation, beam_load_arrays<T>& out) {
  detail::update_beams_over<Model, Loop, true>(b, begin, end, element_arrays<P>{position, orientation}, out);
}

}  // namespace dbm
