// dbm — the library's one pi and its one circular-section formula (A, I, J),
// for every header: kernels, set-up, the lattice and its specimen builder.
#pragma once

#include <dbm/error.hpp>

namespace dbm {
namespace detail {

template <class T>
DBM_INLINE T pi() {
  return T(3.14159265358979323846);
}

/// Area, second moment and polar moment of a circular section of radius r:
/// A = pi r^2, I = pi r^4 / 4, J = pi r^4 / 2.
template <class T>
struct section_moments {
  T A, I, J;
};
template <class T>
section_moments<T> circular_section(const T& r) {
  const T p = pi<T>();
  return section_moments<T>{p * r * r, p * r * r * r * r / T(4), p * r * r * r * r / T(2)};
}

}  // namespace detail
}  // namespace dbm
