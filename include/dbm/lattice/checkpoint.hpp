// dbm — the checkpoint file format of the reference lattice integrator
// (docs/robustness.md, "Checkpoints").
//
// A file is  magic | format version | payload size | payload | checksum,
// native byte order and raw scalars (a restart continues bit for bit), the
// checksum (64-bit FNV-1a) over everything before it.  What the payload holds
// is the integrator's business (integrator::save_checkpoint); this header
// frames it, writes it atomically (a temporary file, then a rename) and, on
// reading, refuses with dbm::io_error naming the file what is not such a file,
// another format version, a truncated or a corrupted one.
#pragma once

#include <dbm/error.hpp>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <type_traits>
#include <vector>

namespace dbm {
namespace lattice {
namespace checkpoint {

/// Format version this build writes and reads.  2: the beam state is the
/// kernel's field list (beam_kernel.hpp), in its order; 3: that list holds the
/// default closure's onset state; 4: the dissipation split's booking, and the
/// caller's part (integrator::set_checkpoint's extension) after the lattice's;
/// 5: the energies hold the contacts' (the cylinder harness's curve points with
/// them, and the unbonded pairs' overlaps); 6: the contacts' tangential springs
/// and friction dissipation (contact_list::slips), after the groups.
inline constexpr std::uint32_t version = 6;
inline constexpr char magic[8] = {'D', 'B', 'M', 'C', 'K', 'P', 'T', '\0'};

/// FNV-1a, 64 bits.
inline std::uint64_t checksum(const char* p, std::size_t n) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t k = 0; k < n; ++k) h = (h ^ std::uint8_t(p[k])) * 1099511628211ull;
  return h;
}

/// Appends raw values to a byte string.
struct writer {
  std::string bytes;
  void raw(const void* p, std::size_t n) { bytes.append(static_cast<const char*>(p), n); }
  template <class V>
  void value(const V& v) {
    static_assert(std::is_trivially_copyable<V>::value, "checkpoint values are raw bytes");
    raw(&v, sizeof v);
  }
  /// A size, then the elements (raw bytes).
  template <class V>
  void values(const std::vector<V>& v) {
    static_assert(std::is_trivially_copyable<V>::value, "checkpoint values are raw bytes");
    value(std::uint64_t(v.size()));
    raw(v.data(), v.size() * sizeof(V));
  }
  void text(const std::string& s) {
    value(std::uint64_t(s.size()));
    raw(s.data(), s.size());
  }
};

/// Reads raw values back, in the order they were written.  The integrator
/// checks its payload's size first; a read past the end (a caller's part of
/// another layout) throws dbm::io_error starting with `where`.
struct reader {
  const std::string& bytes;
  std::size_t at = 0;
  std::string where = "dbm: checkpoint ";
  void raw(void* p, std::size_t n) {
    if (n > bytes.size() - at)
      throw dbm::io_error(where + "ends inside a value (" + std::to_string(n) + " bytes at byte " +
                          std::to_string(at) + " of " + std::to_string(bytes.size()) + ")");
    std::memcpy(p, bytes.data() + at, n);
    at += n;
  }
  template <class V>
  V value() {
    static_assert(std::is_trivially_copyable<V>::value, "checkpoint values are raw bytes");
    V v;
    raw(&v, sizeof v);
    return v;
  }
  template <class V>
  std::vector<V> values() {
    const auto n = value<std::uint64_t>();
    if (n > (bytes.size() - at) / sizeof(V))
      throw dbm::io_error(where + "holds a list of " + std::to_string(n) + " values, longer than what is left");
    std::vector<V> v(static_cast<std::size_t>(n));
    raw(v.data(), v.size() * sizeof(V));
    return v;
  }
  std::string text() {
    const auto n = value<std::uint64_t>();
    if (n > bytes.size() - at)
      throw dbm::io_error(where + "holds a text of " + std::to_string(n) + " bytes, longer than what is left");
    std::string s(bytes.data() + at, std::size_t(n));
    at += std::size_t(n);
    return s;
  }
  bool done() const { return at == bytes.size(); }
};

/// "dbm: checkpoint 'path' ": the start of every message about that file.
inline std::string about(const std::string& path) { return "dbm: checkpoint '" + path + "' "; }

/// Frames the payload and writes it to path through path + ".tmp" and a rename,
/// so that an interrupted write leaves the previous checkpoint whole.
inline void write_file(const std::string& path, const std::string& payload) {
  writer w;
  w.raw(magic, sizeof magic);
  w.value(version);
  w.value(std::uint64_t(payload.size()));
  w.bytes += payload;
  w.value(checksum(w.bytes.data(), w.bytes.size()));
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f.write(w.bytes.data(), std::streamsize(w.bytes.size()));
    f.flush();
    if (!f) throw dbm::io_error("dbm: cannot write checkpoint '" + tmp + "'");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw dbm::io_error("dbm: cannot rename checkpoint '" + tmp + "' to '" + path + "'");
}

/// The payload of the checkpoint at path, after the file's own checks: its
/// magic, its format version, its size, its checksum (in that order: integrity
/// before meaning).
inline std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw dbm::io_error("dbm: cannot open checkpoint '" + path + "'");
  const std::string buf((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const std::string where = about(path);
  constexpr std::size_t head = sizeof magic + 4 + 8;
  if (buf.size() < sizeof magic || std::memcmp(buf.data(), magic, sizeof magic) != 0)
    throw dbm::io_error(where + "is not a dbm checkpoint");
  if (buf.size() < head) throw dbm::io_error(where + "is truncated in its header");
  reader r{buf, sizeof magic};
  const auto v = r.value<std::uint32_t>();
  if (v != version)
    throw dbm::io_error(where + "has format version " + std::to_string(v) + "; this build reads version " +
                        std::to_string(version));
  const auto payload = r.value<std::uint64_t>();
  if (payload > buf.size() || buf.size() - head < payload + 8)
    throw dbm::io_error(where + "is truncated: " + std::to_string(buf.size()) + " of " +
                        std::to_string(head + payload + 8) + " bytes");
  if (buf.size() != head + payload + 8)
    throw dbm::io_error(where + "has " + std::to_string(buf.size() - head - payload - 8) + " trailing bytes");
  reader tail{buf, std::size_t(head + payload)};
  if (tail.value<std::uint64_t>() != checksum(buf.data(), std::size_t(head + payload)))
    throw dbm::io_error(where + "is corrupted (checksum mismatch)");
  return buf.substr(head, std::size_t(payload));
}

}  // namespace checkpoint
}  // namespace lattice
}  // namespace dbm
