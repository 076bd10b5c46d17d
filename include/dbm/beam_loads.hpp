// dbm — the loads of update_beams onto the elements: scatter and gather.
//
// update_beams (beam_arrays.hpp) writes per beam the force on element 1 (that
// on element 2 is its opposite) and the moment on each end, world frame.  A
// host sums them per element in one of two ways:
//  - scatter_loads: one pass over the beams adding to both ends' elements;
//    serial (two beams of one element would write the same entry);
//  - element_ends + gather_loads: per element, its beam ends in a fixed order
//    (increasing beam index), summed by the element itself: parallel over
//    elements without atomics, and bit-identical for any number of threads (what
//    the reference integrator does).
// Both add to the host's arrays (force, torque: 3 scalars per element at a
// stride), which may hold other forces already.
#pragma once

#include <dbm/beam_arrays.hpp>
#include <dbm/error.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace dbm {

/// Per element, the ends of its beams: ends[offset[e] .. offset[e + 1]) are
/// 2 b (element 1 of beam b) or 2 b + 1 (element 2), in increasing b.
struct element_ends {
  std::vector<int> offset, ends;
  int element_count() const { return offset.empty() ? 0 : int(offset.size()) - 1; }
};

/// The ends of n beams between elements i[b], j[b] of n_elements elements.
/// Throws parameter_error for an index outside [0, n_elements).
inline element_ends make_element_ends(const int* i, const int* j, std::size_t n, int n_elements) {
  if (n_elements < 0) throw parameter_error("n_elements", double(n_elements), ">= 0");
  element_ends e;
  e.offset.assign(std::size_t(n_elements) + 1, 0);
  for (std::size_t b = 0; b < n; ++b)
    for (int v : {i[b], j[b]}) {
      if (v < 0 || v >= n_elements)
        throw parameter_error("element index of beam " + std::to_string(b), double(v),
                              "[0, " + std::to_string(n_elements) + ")");
      ++e.offset[std::size_t(v) + 1];
    }
  for (int k = 0; k < n_elements; ++k) e.offset[std::size_t(k) + 1] += e.offset[std::size_t(k)];
  e.ends.resize(std::size_t(e.offset.back()));
  std::vector<int> fill(e.offset.begin(), e.offset.end() - 1);
  for (std::size_t b = 0; b < n; ++b) {
    e.ends[std::size_t(fill[std::size_t(i[b])]++)] = int(2 * b);
    e.ends[std::size_t(fill[std::size_t(j[b])]++)] = int(2 * b + 1);
  }
  return e;
}

/// The ends of the beams of b.
template <class T>
element_ends make_element_ends(const beam_arrays<T>& b, int n_elements) {
  return make_element_ends(b.i.data(), b.j.data(), b.size(), n_elements);
}

/// The summed beam force F and moment M on element e, in its ends' fixed
/// order, summed in A (the loads' T or wider: float beams, double sums).
template <class T, class A>
DBM_INLINE void element_loads(const element_ends& ends, int e, const beam_load_arrays<T>& loads, A F[3],
                              A M[3]) {
  F[0] = F[1] = F[2] = M[0] = M[1] = M[2] = A(0);
  for (int k = ends.offset[std::size_t(e)]; k < ends.offset[std::size_t(e) + 1]; ++k) {
    const std::size_t b = std::size_t(ends.ends[std::size_t(k)] >> 1);
    const bool second = (ends.ends[std::size_t(k)] & 1) != 0;
    const A s = second ? A(-1) : A(1);  // the force on element 2 is minus that on 1
    F[0] += s * A(loads.fx[b]), F[1] += s * A(loads.fy[b]), F[2] += s * A(loads.fz[b]);
    M[0] += A(second ? loads.m2x[b] : loads.m1x[b]);
    M[1] += A(second ? loads.m2y[b] : loads.m1y[b]);
    M[2] += A(second ? loads.m2z[b] : loads.m1z[b]);
  }
}

/// Adds the beams' loads to elements [first, last): force[stride e + c] and
/// torque[stride e + c], c = 0, 1, 2.  Safe to call from several threads on
/// disjoint element ranges (each element writes only its own entries), e.g.
///   #pragma omp parallel for
///   for (int e = 0; e < n; ++e) dbm::gather_loads(ends, e, e + 1, loads, f, t);
template <class T, class P>
void gather_loads(const element_ends& ends, int first, int last, const beam_load_arrays<T>& loads, P* force,
                  P* torque, int stride = 3) {
  DBM_ASSERT(first >= 0 && last <= ends.element_count());
  for (int e = first; e < last; ++e) {
    T F[3], M[3];
    element_loads(ends, e, loads, F, M);
    for (int c = 0; c < 3; ++c) {
      force[std::size_t(stride) * std::size_t(e) + std::size_t(c)] += P(F[c]);
      torque[std::size_t(stride) * std::size_t(e) + std::size_t(c)] += P(M[c]);
    }
  }
}

/// Adds the loads of beams [begin, end) to both of their elements, one beam
/// after the other (serial: two beams of one element write the same entries).
template <class T, class P>
void scatter_loads(const beam_arrays<T>& b, std::size_t begin, std::size_t end, const beam_load_arrays<T>& loads,
                   P* force, P* torque, int stride = 3) {
  DBM_ASSERT(end <= b.size() && loads.size() >= end);
  for (std::size_t k = begin; k < end; ++k) {
    const std::size_t i = std::size_t(stride) * std::size_t(b.i[k]), j = std::size_t(stride) * std::size_t(b.j[k]);
    const T f[3] = {loads.fx[k], loads.fy[k], loads.fz[k]};
    const T m1[3] = {loads.m1x[k], loads.m1y[k], loads.m1z[k]};
    const T m2[3] = {loads.m2x[k], loads.m2y[k], loads.m2z[k]};
    for (int c = 0; c < 3; ++c) {
      force[i + std::size_t(c)] += P(f[c]);
      force[j + std::size_t(c)] -= P(f[c]);
      torque[i + std::size_t(c)] += P(m1[c]);
      torque[j + std::size_t(c)] += P(m2[c]);
    }
  }
}

}  // namespace dbm
