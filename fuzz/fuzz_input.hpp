// dbm fuzzing — maps arbitrary bytes onto admissible parameters and states, and
// reports a violated property (docs/robustness.md, "Fuzzing").
//
// Values are drawn from the bytes in a fixed order (zeros once the input is
// used up), so that a mutation of a few bytes changes a few values and keeps
// the others: libFuzzer's mutations stay local.  Magnitudes are drawn on log
// scales over many decades, with the limits the kernels are designed for
// reachable exactly: zero, 1e-8 of the scale, exactly the scale, huge values,
// pure modes (a or b exactly 0), exact identities and half turns, D near 1.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <type_traits>

namespace dbm_fuzz {

// ---- failure reports ------------------------------------------------------------

struct named_value {
  named_value() = default;
  template <class V>
  named_value(const char* n, const V& v) : name(n), value(static_cast<long double>(v)) {}
  const char* name = "";
  long double value = 0;
};

/// What the current input set up (parameters, step index), printed with a failure.
struct context {
  static constexpr int capacity = 96;
  named_value notes[capacity];
  int count = 0;

  static context& get() {
    static context c;
    return c;
  }
  void clear() { count = 0; }
  /// Sets (or overwrites) one note.
  void note(const char* name, long double value) {
    for (int i = 0; i < count; ++i)
      if (std::strcmp(notes[i].name, name) == 0) {
        notes[i].value = value;
        return;
      }
    if (count < capacity) notes[count++] = named_value(name, value);
  }
};

inline void note(const char* name, long double value) { context::get().note(name, value); }

[[noreturn]] inline void fail(const char* file, int line, const char* condition,
                              std::initializer_list<named_value> values) {
  std::fprintf(stderr, "\ndbm fuzz: property violated at %s:%d\n  %s\n", file, line, condition);
  for (const named_value& v : values) std::fprintf(stderr, "    %s = %.21Lg\n", v.name, v.value);
  const context& c = context::get();
  if (c.count) std::fprintf(stderr, "  context:\n");
  for (int i = 0; i < c.count; ++i)
    std::fprintf(stderr, "    %s = %.21Lg\n", c.notes[i].name, c.notes[i].value);
  std::fflush(stderr);
  std::abort();  // libFuzzer saves the input as a crash artefact
}

/// DBM_FUZZ_REQUIRE(condition, {"name", value}, ...): abort with the values printed.
#define DBM_FUZZ_REQUIRE(cond, ...)                                          \
  do {                                                                       \
    if (!(cond)) ::dbm_fuzz::fail(__FILE__, __LINE__, #cond, {__VA_ARGS__}); \
  } while (0)

}  // namespace dbm_fuzz

/// DBM_ASSERT(condition), the kernels' precondition checks: on in every build
/// type, and reported with the input's context like a violated property.
#ifndef DBM_ASSERT
#define DBM_ASSERT(cond) \
  ((cond) ? void(0) : ::dbm_fuzz::fail(__FILE__, __LINE__, "DBM_ASSERT(" #cond ")", {}))
#endif

#include <dbm/dbm.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dbm_fuzz {

template <class T>
bool finite(const T& x) {
  return std::isfinite(x);
}
template <class T>
bool finite(const Eigen::Matrix<T, 3, 1>& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

/// a <= x <= b up to rel (relative to the larger of |a|, |b|).
template <class T>
bool between(const T& x, const T& a, const T& b, double rel) {
  const long double lo = std::min<long double>(a, b), hi = std::max<long double>(a, b);
  const long double slack = rel * std::max(std::fabs(lo), std::fabs(hi));
  return x >= lo - slack && x <= hi + slack;
}

template <class T>
constexpr double eps() {
  return static_cast<double>(std::numeric_limits<T>::epsilon());
}

// ---- the byte reader ------------------------------------------------------------

class input {
public:
  input(const std::uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}

  bool exhausted() const { return p_ >= end_; }

  std::uint8_t byte() { return p_ < end_ ? *p_++ : std::uint8_t(0); }

  /// One of n choices.
  unsigned choice(unsigned n) { return byte() % n; }

  bool flag() { return (byte() & 1u) != 0; }

  std::uint32_t u32() {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= std::uint32_t(byte()) << (8 * i);
    return v;
  }

  /// [0, 1], both ends reachable.
  double unit() { return double(u32()) / 4294967295.0; }

  /// [lo, hi], both ends reachable.
  double uniform(double lo, double hi) { return std::clamp(lo + (hi - lo) * unit(), lo, hi); }

  /// Log-uniform in [lo, hi] (0 < lo <= hi), both ends reachable.
  double log_uniform(double lo, double hi) {
    const double u = unit();
    if (u == 0.0) return lo;
    if (u == 1.0) return hi;
    const double l = std::log(lo), h = std::log(hi);
    return std::clamp(std::exp(l + (h - l) * u), lo, hi);
  }

private:
  const std::uint8_t* p_;
  const std::uint8_t* end_;
};

// ---- magnitudes -----------------------------------------------------------------

/// Largest magnitude drawn for T: far beyond any physical value, with room
/// for the kernels' sums of two such values (the true results stay finite).
template <class T>
double huge() {
  return static_cast<double>(std::numeric_limits<T>::max()) / 16.0;
}

/// Smallest positive magnitude drawn for T (a subnormal).
template <class T>
double tiny() {
  return static_cast<double>(std::numeric_limits<T>::denorm_min());
}

/// An opening (>= 0) on the scale `scale` (e.g. an elastic limit): exactly 0,
/// 1e-8 scale, exactly scale, just above it, log-uniform over 1e-12 to 1e6 of
/// it, down to subnormals, or huge.
template <class T>
T opening(input& in, double scale) {
  const unsigned c = in.choice(10);
  const double u = in.log_uniform(1e-12, 1e6);  // always drawn: fixed layout
  switch (c) {
    case 0: return T(0);
    case 1: return T(1e-8 * scale);
    case 2: return T(scale);
    case 3: return T(scale * (1.0 + 1e-8));
    case 4: return T(in.log_uniform(tiny<T>(), std::max(tiny<T>(), 1e-8 * scale)));
    case 5: return T(in.log_uniform(std::min(huge<T>(), 1e6 * scale), huge<T>()));
    default: return T(std::min(u * scale, huge<T>()));
  }
}

/// A fraction w in [0, 1]: exactly 0, exactly 1, 1e-8, 1 - 1e-8 or uniform.
inline double fraction(input& in) {
  const unsigned c = in.choice(6);
  const double u = in.unit();
  switch (c) {
    case 0: return 0.0;
    case 1: return 1.0;
    case 2: return 1e-8;
    case 3: return 1.0 - 1e-8;
    default: return u;
  }
}

// ---- directions and rotations -----------------------------------------------------

template <class T>
using vec3 = Eigen::Matrix<T, 3, 1>;

/// A unit vector: the six axis directions exactly, nearly -x (the frame
/// construction switches there), or a uniform-ish direction.
template <class T>
vec3<T> direction(input& in) {
  const unsigned c = in.choice(10);
  const double x = in.uniform(-1, 1), y = in.uniform(-1, 1), z = in.uniform(-1, 1);
  switch (c) {
    case 0: return vec3<T>(T(1), T(0), T(0));
    case 1: return vec3<T>(T(-1), T(0), T(0));
    case 2: return vec3<T>(T(0), T(1), T(0));
    case 3: return vec3<T>(T(0), T(-1), T(0));
    case 4: return vec3<T>(T(0), T(0), T(1));
    case 5: return vec3<T>(T(0), T(0), T(-1));
    case 6: {  // within 1e-8 of -x (or +x): the branch of frame_from_axis
      const vec3<T> v(static_cast<T>(x < 0 ? -1 : 1), static_cast<T>(1e-8 * y),
                      static_cast<T>(1e-8 * z));
      return v / std::sqrt(v.squaredNorm());
    }
    default: {
      const vec3<T> v(static_cast<T>(x), static_cast<T>(y), static_cast<T>(z));
      const T n2 = v.squaredNorm();
      if (!(n2 > T(1e-6))) return vec3<T>(T(1), T(0), T(0));
      return v / std::sqrt(n2);
    }
  }
}

template <class T>
Eigen::Quaternion<T> normalised(const Eigen::Quaternion<T>& q) {
  return Eigen::Quaternion<T>(q.coeffs() / std::sqrt(q.coeffs().squaredNorm()));
}

/// A unit quaternion: exact identity, exact half turns about x, y, z or about
/// a drawn axis, tiny (1e-12 .. 1e-2 rad), exact pi, or arbitrary angles;
/// either sign (q and -q are the same rotation).
template <class T>
Eigen::Quaternion<T> rotation(input& in) {
  const unsigned c = in.choice(10);
  const bool negate = in.flag();
  const vec3<T> axis = direction<T>(in);
  const double small = in.log_uniform(1e-12, 1e-2);
  const double any = in.uniform(0, 3.14159265358979323846);
  Eigen::Quaternion<T> q;
  switch (c) {
    case 0: q = Eigen::Quaternion<T>::Identity(); break;
    case 1: q = Eigen::Quaternion<T>(T(0), T(1), T(0), T(0)); break;
    case 2: q = Eigen::Quaternion<T>(T(0), T(0), T(1), T(0)); break;
    case 3: q = Eigen::Quaternion<T>(T(0), T(0), T(0), T(1)); break;
    case 4: q = Eigen::Quaternion<T>(T(0), axis.x(), axis.y(), axis.z()); break;
    case 5:
    case 6: q = Eigen::Quaternion<T>(Eigen::AngleAxis<T>(T(small), axis)); break;
    default: q = Eigen::Quaternion<T>(Eigen::AngleAxis<T>(T(any), axis)); break;
  }
  q = normalised(q);
  if (negate) q.coeffs() = -q.coeffs();
  return q;
}

// ---- material, section and damage state ---------------------------------------------

/// A beam's material and section as drawn, before validation.
template <class T>
struct material {
  T L0, radius, E0, nu, A_voronoi, G_f_I, eps_e_I, alpha;
  /// Index of the parameter replaced by an inadmissible value (NaN, +-inf,
  /// 0, negative, nu at or beyond -1 or 0.5), which set-up must reject; -1
  /// when none.  Order: E0, radius, A_voronoi, nu, G_f_I, eps_e_I, alpha, L0.
  int poisoned = -1;
};

/// Material and section of a beam of rest length L0: E0 over 12 decades, nu
/// in (-1, 0.5) with its limits approached to 1e-8 (1e-6 in float), radius 1e-3 .. 2 L0, the
/// Voronoi face 0.1 .. 100 beam sections, eps_e,I 1e-7 .. 0.1, alpha 0.1 .. 100,
/// and G_f,I relative to the smallest energy without snap-back
/// (dbm::minimum_fracture_energy): exactly it (rejected: the bound is strict),
/// just above it, or 0.3 .. 1e4 times it (rejected below 1).
template <class T>
material<T> draw_material(input& in, double L0) {
  material<T> m{};
  m.L0 = T(L0);
  m.E0 = T(in.log_uniform(1.0, 1e12));
  {
    // Within 1e-8 of the limits (1e-6 in float, whose spacing near 1 is 6e-8).
    const double gap = std::is_same_v<T, float> ? 1e-6 : 1e-8;
    const unsigned c = in.choice(6);
    const double u = in.uniform(-1, 0.5);
    m.nu = c == 0 ? T(0) : c == 1 ? T(-1 + gap) : c == 2 ? T(0.5 - gap) : T(u);
  }
  m.radius = T(L0 * in.log_uniform(1e-3, 2.0));
  m.A_voronoi = T(3.14159265358979323846 * double(m.radius) * double(m.radius) *
                  in.log_uniform(0.1, 100.0));
  m.eps_e_I = T(in.log_uniform(1e-7, 0.1));
  {
    const unsigned c = in.choice(4);
    const double u = in.log_uniform(0.1, 100.0);
    m.alpha = c == 0 ? T(1) : T(u);
  }
  // G relative to the bound; the bound itself needs valid parameters, so it is
  // computed before any poisoning (with a placeholder energy).
  double G_min = 1.0;
  const unsigned gc = in.choice(8);
  const double factor = in.log_uniform(0.3, 1e4);
  try {
    G_min = dbm::minimum_fracture_energy(
        dbm::beam_section<T>{m.L0, m.radius, m.E0, m.nu, m.A_voronoi},
        dbm::make_damage_parameters(T(1), m.eps_e_I, m.alpha));
  } catch (const dbm::parameter_error&) {
    // nu exactly at a limit after rounding to T, or the like: any G will be rejected.
  }
  m.G_f_I = gc == 0 ? T(G_min) : gc == 1 ? T(G_min * (1 + 1e-6)) : T(G_min * factor);

  // Poison one parameter (1 input in 8) with a value set-up must reject.
  const unsigned pc = in.choice(64);
  const unsigned bc = in.choice(6);
  const double mag = std::min(in.log_uniform(1e-300, 1e300), huge<T>());  // no overflow in T
  if (pc < 8) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    T* targets[] = {&m.E0, &m.radius, &m.A_voronoi, &m.nu, &m.G_f_I, &m.eps_e_I, &m.alpha, &m.L0};
    if (pc == 3) {  // nu outside (-1, 0.5)
      const double bad[] = {nan, inf, -inf, -1.0, 0.5, bc % 2 ? -1.0 - mag : 0.5 + mag};
      m.nu = T(bad[bc]);
    } else {
      const double bad[] = {nan, inf, -inf, 0.0, -0.0, -mag};
      *targets[pc] = T(bad[bc]);
    }
    m.poisoned = static_cast<int>(pc);
  }
  note("L0", m.L0);
  note("radius", m.radius);
  note("E0", m.E0);
  note("nu", m.nu);
  note("A_voronoi", m.A_voronoi);
  note("G_f_I", m.G_f_I);
  note("G_f_I / minimum", double(m.G_f_I) / G_min);
  note("eps_e_I", m.eps_e_I);
  note("alpha", m.alpha);
  note("poisoned", m.poisoned);
  return m;
}

/// An admissible damage history: fresh, damaged (1 - D log-uniform down to
/// 1e-300, or 1e-30 in float), D = 1e-8 (1e-6 in float), D near 1
/// (1 - D = 1e-8 .. 1e-300, or 1e-30 in float), or broken.
template <class T>
dbm::damage_state<T> draw_damage_state(input& in) {
  const unsigned c = in.choice(6);
  const double floor = std::is_same_v<T, float> ? 1e-30 : 1e-300;
  const double small_D = std::is_same_v<T, float> ? 1e-6 : 1e-8;
  const double u = in.log_uniform(floor, 1.0);
  const double near_one = in.log_uniform(floor, 1e-8);
  dbm::damage_state<T> s;
  switch (c) {
    case 0: break;
    case 1: s.one_minus_D = T(u); break;
    case 2: s.one_minus_D = T(1 - small_D); break;
    case 3: s.one_minus_D = T(near_one); break;
    case 4: s.one_minus_D = T(0); s.broken = true; break;
    default: break;
  }
  note("initial 1 - D", s.one_minus_D);
  note("initial broken", s.broken);
  return s;
}

/// A beam's material and its pseudo-mode constants drawn from the input: rest
/// length log-uniform in [1e-6, 1e3], either K_shear form.  draw_constants
/// returns false when set-up rejects them, a correct rejection (inadmissible, or
/// a law that would snap back); accepting a poisoned parameter is a violation.
template <class T>
struct admissible_beam {
  material<T> mat;
  dbm::pseudo_mode_constants<T> constants;
};

template <class T>
bool draw_constants(input& in, admissible_beam<T>& out) {
  const double L0 = in.log_uniform(1e-6, 1e3);
  out.mat = draw_material<T>(in, L0);
  const material<T>& mat = out.mat;
  const auto form = in.flag() ? dbm::shear_stiffness_form::printed
                              : dbm::shear_stiffness_form::euler_bernoulli;
  note("printed K_shear", form == dbm::shear_stiffness_form::printed);
  try {
    out.constants = dbm::make_pseudo_mode_constants(
        dbm::beam_section<T>{mat.L0, mat.radius, mat.E0, mat.nu, mat.A_voronoi},
        dbm::make_damage_parameters(mat.G_f_I, mat.eps_e_I, mat.alpha), form);
  } catch (const dbm::parameter_error&) {
    return false;
  }
  DBM_FUZZ_REQUIRE(mat.poisoned < 0, {"accepted inadmissible parameter", mat.poisoned});
  return true;
}

}  // namespace dbm_fuzz

/// The libFuzzer entry point of a target whose run<T>(input&) is templated on
/// the scalar: the first flag of the input chooses float or double.
#define DBM_FUZZ_ENTRY_FLOAT_DOUBLE(run)                                                \
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) { \
    dbm_fuzz::context::get().clear();                                                   \
    dbm_fuzz::input in(data, size);                                                     \
    const bool single = in.flag();                                                      \
    dbm_fuzz::note("float", single);                                                    \
    if (single) run<float>(in);                                                         \
    else run<double>(in);                                                               \
    return 0;                                                                           \
  }
