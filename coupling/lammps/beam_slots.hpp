// dbm on LAMMPS: a beam's per-atom slot, the kernel's field list
// (beam_kernel.hpp) as flat scalars, constants then state.  No LAMMPS or MPI
// here: the test suite runs the slot path too (tests/unit/test_beam_kernel.cpp).
#pragma once

#include <dbm/beam_kernel.hpp>

namespace dbm {
namespace lammps {

/// Scalars per beam slot (element indices are not stored: the slot's link
/// says who the partner is).
inline constexpr int beam_constant_width = int(beam_constants<double>::count);
inline constexpr int beam_slot_width = beam_constant_width + int(beam_state<double>::count);
/// Ints per beam slot: partner tag (0: empty slot), slot index of the beam in
/// the partner, global beam id.
inline constexpr int link_width = 3;

/// The beam's kernel constants and state into a slot, field by field.
template <class T>
void pack_beam(const damaging_beam<T>& b, T* s) {
  int k = 0;
  for_each_field(kernel_constants(b), [&](const char*, T v) { s[k++] = v; });
  for_each_field(kernel_state(b), [&](const char*, T v) { s[k++] = v; });
}
template <class T>
beam_constants<T> slot_constants(const T* s) {
  beam_constants<T> c;
  int k = 0;
  for_each_field(c, [&](const char*, T& v) { v = s[k++]; });
  return c;
}
template <class T>
beam_state<T> slot_state(const T* s) {
  beam_state<T> st;
  int k = beam_constant_width;
  for_each_field(st, [&](const char*, T& v) { v = s[k++]; });
  return st;
}
/// Only the state changes during a run, and of it only what Model's kernel
/// writes (for_each_written_field): write that back.
template <class Model, class T>
void store_slot_state(const beam_state<T>& st, T* s) {
  T* state = s + beam_constant_width;
  for_each_written_field<Model>(st, [state](const char*, T v, std::size_t i) { state[i] = v; });
}

/// One beam evaluated from its slot by the shared kernel (beam_step), the
/// state written back; x1, x2 positions, q1, q2 quaternions (x, y, z, w).
template <class Model, class T>
beam_step_result<T> evaluate_slot(T* s, const T* x1, const T* q1, const T* x2, const T* q2) {
  const beam_constants<T> c = slot_constants(s);
  beam_state<T> st = slot_state(s);
  const beam_step_result<T> r = beam_step<Model>(c, st, x1, q1, x2, q2);
  store_slot_state<Model>(st, s);
  return r;
}

}  // namespace lammps
}  // namespace dbm
