// dbm — output of a lattice run: VTK XML PolyData for ParaView, a .pvd time
// series, CSV curves (docs/model.md section 9, "Output").  Standard library only.
//
// Two promises, for every writer here:
//   - no half-written file: a .vtp or .pvd is written to `path + ".tmp"` and
//     renamed over `path`, so an interrupted run leaves either the previous
//     version or the new one (a crash of the process, not a power loss: there
//     is no fsync); a CSV grows during the run, in whole lines (csv_writer);
//   - no silent NaN: a NaN or an infinity is refused with a std::runtime_error
//     naming the array (or column), the element, beam or row and the value,
//     before anything is written; the previous file stays intact.
//
// VTK layout: two files per snapshot, `<stem>_elements.vtp` (elements as points
// and Verts, point data radius, damage, velocity) and `<stem>_beams.vtp` (the
// same points, beams as Lines, cell data D and broken).  One file holding both
// would need cell arrays of length n_verts + n_lines, verts first, with made-up
// D values for the verts: every reader and filter (ParaView's Threshold on D,
// a script indexing beams) would have to know that offset.  Two files keep
// every array exactly one value per element or per beam.
//
// Numbers are printed with max_digits10 digits in the classic "C" locale (a
// global locale with a decimal comma would otherwise corrupt the files), so
// they read back bit-identical.
#pragma once

#include <dbm/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <locale>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace dbm {
// Internals in their own dbm::detail::io, named in full below: nothing here can
// collide with, or hide, another header's dbm::detail or dbm::lattice::detail.
namespace detail {
namespace io {

inline std::string format_value(double v) {
  std::ostringstream os;
  os.imbue(std::locale::classic());
  os.precision(std::numeric_limits<double>::max_digits10);
  os << v;
  return os.str();
}

/// Throws unless v is finite: `what` names the array or column, `where` the
/// element, beam or row.
inline void require_finite(double v, const std::string& what, const std::string& where) {
  if (!std::isfinite(v))
    throw dbm::io_error("dbm output: " + what + " of " + where + " is " + format_value(v) +
                             "; refusing to write a non-finite value");
}

inline std::string xml_escape(const std::string& s) {
  std::string r;
  r.reserve(s.size());
  for (char c : s) switch (c) {
      case '&': r += "&amp;"; break;
      case '<': r += "&lt;"; break;
      case '>': r += "&gt;"; break;
      case '"': r += "&quot;"; break;
      case '\'': r += "&apos;"; break;
      default: r += c;
    }
  return r;
}

/// A classic-locale, full-precision text buffer for the VTK writers.
class text {
public:
  text() {
    os_.imbue(std::locale::classic());
    os_.precision(std::numeric_limits<double>::max_digits10);
  }
  template <class V>
  text& operator<<(const V& v) {
    os_ << v;
    return *this;
  }
  std::string str() const { return os_.str(); }

private:
  std::ostringstream os_;
};

inline void open_array(text& t, const char* type, const char* name, int components) {
  t << "        <DataArray type=\"" << type << "\"";
  if (name) t << " Name=\"" << name << "\"";
  if (components > 1) t << " NumberOfComponents=\"" << components << "\"";
  t << " format=\"ascii\">\n";
}
inline void close_array(text& t) { t << "        </DataArray>\n"; }

inline void open_file(text& t) {
  // Version 0.1: offsets without the leading 0, read by every VTK since 5.
  t << "<?xml version=\"1.0\"?>\n"
       "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
       "  <PolyData>\n";
}
inline void close_file(text& t) { t << "    </Piece>\n  </PolyData>\n</VTKFile>\n"; }

template <class Positions>
void write_points(text& t, const Positions& x) {
  t << "      <Points>\n";
  open_array(t, "Float64", nullptr, 3);
  for (const auto& p : x)
    t << double(p[0]) << ' ' << double(p[1]) << ' ' << double(p[2]) << '\n';
  close_array(t);
  t << "      </Points>\n";
}

/// D of a beam for output: 1 once broken, whatever 1 - D holds.
template <class Beam>
double beam_damage(const Beam& b) {
  return b.damage.broken ? 1.0 : 1.0 - double(b.damage.one_minus_D);
}

inline std::string element_name(std::size_t i) { return "element " + std::to_string(i); }
inline std::string beam_name(std::size_t b) { return "beam " + std::to_string(b); }

}  // namespace io
}  // namespace detail

namespace lattice {

/// Writes `content` to path + ".tmp", then renames it over path (what every
/// writer here does; public for the other files of a run, e.g. a summary).  On
/// failure the temporary is removed, path is untouched and std::runtime_error
/// names the file.
inline void write_file_atomically(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw dbm::io_error("dbm output: cannot open '" + tmp + "' for writing");
    f.write(content.data(), static_cast<std::streamsize>(content.size()));
    f.close();
    if (!f) {
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      throw dbm::io_error("dbm output: writing '" + tmp + "' failed (disk full?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);  // replaces path atomically (same directory)
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw dbm::io_error("dbm output: cannot rename '" + tmp + "' to '" + path +
                             "': " + ec.message());
  }
}

/// The two files of one VTK snapshot.
struct vtk_files {
  std::string elements;  ///< <stem>_elements.vtp: points + Verts, point data
  std::string beams;     ///< <stem>_beams.vtp: points + Lines, cell data
};

/// The file names write_vtk(path, ...) writes (a trailing ".vtp" of path is
/// dropped, so "out/step.vtp" gives out/step_elements.vtp, out/step_beams.vtp).
inline vtk_files vtk_file_names(const std::string& path) {
  std::string stem = path;
  if (stem.size() > 4 && stem.compare(stem.size() - 4, 4, ".vtp") == 0) stem.resize(stem.size() - 4);
  return {stem + "_elements.vtp", stem + "_beams.vtp"};
}

/// Writes a snapshot of the lattice as two VTK XML PolyData files (ASCII, see
/// the top of this file for why two), each through tmp + rename:
///   elements: points = element positions, one Vert per element; point data
///     `radius` (element_radius), `damage` (mean D of the element's beams,
///     broken beams counted as D = 1), `velocity` (3 components);
///   beams: the same points, one Line (i, j) per beam; cell data `D` (1 for a
///     broken beam) and `broken` (0/1).
/// Integrator: anything with element_count(), beam_count(), positions(),
/// velocities() and beams() (damaging_beam: bond.i, bond.j, damage), e.g.
/// dbm::lattice::integrator<T, Model>.  element_radius: one radius per element
/// (the integrator does not store them).  Throws std::invalid_argument for a
/// size mismatch and std::runtime_error for a non-finite value (nothing is
/// written then) or an I/O failure.  Returns the names of the files written.
template <class Integrator>
vtk_files write_vtk(const std::string& path, const Integrator& lat,
                    const std::vector<double>& element_radius) {
  namespace io = dbm::detail::io;
  using io::require_finite;
  const std::size_t n = static_cast<std::size_t>(lat.element_count());
  const std::size_t nb = static_cast<std::size_t>(lat.beam_count());
  const auto& x = lat.positions();
  const auto& v = lat.velocities();
  const auto& beams = lat.beams();
  if (element_radius.size() != n)
    throw std::invalid_argument("dbm write_vtk: element_radius has " +
                                std::to_string(element_radius.size()) + " values for " +
                                std::to_string(n) + " elements");

  // Everything is checked before the first byte is written.
  static const char* const axis[3] = {"[0]", "[1]", "[2]"};
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      require_finite(double(x[i][k]), std::string("position") + axis[k], io::element_name(i));
      require_finite(double(v[i][k]), std::string("velocity") + axis[k], io::element_name(i));
    }
    require_finite(element_radius[i], "radius", io::element_name(i));
  }
  std::vector<double> D(nb), damage_sum(n, 0.0);
  std::vector<int> degree(n, 0);
  for (std::size_t b = 0; b < nb; ++b) {
    D[b] = io::beam_damage(beams[b]);
    require_finite(D[b], "D", io::beam_name(b));
    const auto i = static_cast<std::size_t>(beams[b].bond.i), j = static_cast<std::size_t>(beams[b].bond.j);
    if (i >= n || j >= n)
      throw std::invalid_argument("dbm write_vtk: beam " + std::to_string(b) +
                                  " joins an element outside [0, " + std::to_string(n) + ")");
    damage_sum[i] += D[b], damage_sum[j] += D[b];
    ++degree[i], ++degree[j];
  }

  const vtk_files files = vtk_file_names(path);
  {
    io::text t;
    io::open_file(t);
    t << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"" << n
      << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
    t << "      <PointData Scalars=\"damage\" Vectors=\"velocity\">\n";
    io::open_array(t, "Float64", "radius", 1);
    for (double r : element_radius) t << r << '\n';
    io::close_array(t);
    io::open_array(t, "Float64", "damage", 1);
    for (std::size_t i = 0; i < n; ++i) t << (degree[i] ? damage_sum[i] / degree[i] : 0.0) << '\n';
    io::close_array(t);
    io::open_array(t, "Float64", "velocity", 3);
    for (const auto& u : v) t << double(u[0]) << ' ' << double(u[1]) << ' ' << double(u[2]) << '\n';
    io::close_array(t);
    t << "      </PointData>\n";
    io::write_points(t, x);
    t << "      <Verts>\n";
    io::open_array(t, "Int64", "connectivity", 1);
    for (std::size_t i = 0; i < n; ++i) t << i << '\n';
    io::close_array(t);
    io::open_array(t, "Int64", "offsets", 1);
    for (std::size_t i = 0; i < n; ++i) t << i + 1 << '\n';
    io::close_array(t);
    t << "      </Verts>\n";
    io::close_file(t);
    write_file_atomically(files.elements, t.str());
  }
  {
    io::text t;
    io::open_file(t);
    t << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"0\" NumberOfLines=\"" << nb
      << "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
    t << "      <CellData Scalars=\"D\">\n";
    io::open_array(t, "Float64", "D", 1);
    for (double d : D) t << d << '\n';
    io::close_array(t);
    io::open_array(t, "UInt8", "broken", 1);
    for (const auto& b : beams) t << (b.damage.broken ? 1 : 0) << '\n';
    io::close_array(t);
    t << "      </CellData>\n";
    io::write_points(t, x);
    t << "      <Lines>\n";
    io::open_array(t, "Int64", "connectivity", 1);
    for (const auto& b : beams) t << b.bond.i << ' ' << b.bond.j << '\n';
    io::close_array(t);
    io::open_array(t, "Int64", "offsets", 1);
    for (std::size_t b = 0; b < nb; ++b) t << 2 * (b + 1) << '\n';
    io::close_array(t);
    t << "      </Lines>\n";
    io::close_file(t);
    write_file_atomically(files.beams, t.str());
  }
  return files;
}

/// A ParaView collection (.pvd) of a time series, rewritten (tmp + rename) on
/// construction and on every add(), so that an interrupted run still has a
/// valid collection of the snapshots written so far.
class pvd_writer {
public:
  explicit pvd_writer(std::string path) : path_(std::move(path)) { write(); }

  /// Adds a snapshot.  filename is written as given: ParaView resolves a
  /// relative name against the .pvd's own directory.  Times must be finite and
  /// strictly increasing (two entries at one time would be read as two parts
  /// of one multiblock dataset).
  void add(double time, const std::string& filename) {
    namespace io = dbm::detail::io;
    io::require_finite(time, "time", "pvd entry " + std::to_string(entries_.size()));
    if (!entries_.empty() && !(time > entries_.back().first))
      throw dbm::io_error("dbm pvd_writer: time " + io::format_value(time) +
                               " is not after the previous entry's " +
                               io::format_value(entries_.back().first));
    entries_.emplace_back(time, filename);
    write();
  }

  const std::string& path() const { return path_; }
  std::size_t size() const { return entries_.size(); }

private:
  void write() const {
    namespace io = dbm::detail::io;
    io::text t;
    t << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <Collection>\n";
    for (const auto& e : entries_)
      t << "    <DataSet timestep=\"" << e.first << "\" group=\"\" part=\"0\" file=\""
        << io::xml_escape(e.second) << "\"/>\n";
    t << "  </Collection>\n</VTKFile>\n";
    write_file_atomically(path_, t.str());
  }

  std::string path_;
  std::vector<std::pair<double, std::string>> entries_;
};

/// A VTK time series in one directory: write(lat, radius) writes the snapshot
/// dir/<name>_<step>_elements.vtp and ..._beams.vtp (step = lat.steps(), 9
/// digits) and adds them at lat.time() to dir/<name>_elements.pvd and
/// dir/<name>_beams.pvd (open either or both in ParaView).
class vtk_series {
public:
  explicit vtk_series(const std::string& dir, const std::string& name = "lattice")
      : dir_(make_dir(dir)), name_(name),
        elements_((dir_ / (name + "_elements.pvd")).string()),
        beams_((dir_ / (name + "_beams.pvd")).string()) {}

  template <class Integrator>
  vtk_files write(const Integrator& lat, const std::vector<double>& element_radius) {
    const std::string stem = stem_of(static_cast<long>(lat.steps()));
    const vtk_files files = write_vtk((dir_ / stem).string(), lat, element_radius);
    const vtk_files rel = vtk_file_names(stem);
    elements_.add(double(lat.time()), rel.elements);
    beams_.add(double(lat.time()), rel.beams);
    return files;
  }

  /// Lists in the collections the frame of this step and time that an earlier
  /// run wrote into the same directory (a restart: the frame is not written).
  void add_written(long steps, double time) {
    const vtk_files rel = vtk_file_names(stem_of(steps));
    elements_.add(time, rel.elements);
    beams_.add(time, rel.beams);
  }

  std::size_t size() const { return elements_.size(); }
  const pvd_writer& elements() const { return elements_; }
  const pvd_writer& beams() const { return beams_; }

private:
  std::string stem_of(long steps) const {
    char step[32];
    std::snprintf(step, sizeof step, "%09ld", steps);
    return name_ + "_" + step;
  }
  static std::filesystem::path make_dir(const std::string& dir) {
    std::filesystem::create_directories(dir);
    return dir;
  }
  std::filesystem::path dir_;
  std::string name_;
  pvd_writer elements_, beams_;
};

/// A CSV file of measured curves: a header of column names, then rows of
/// numbers printed with max_digits10 digits.  Rows are streamed to the file
/// itself (a long run's data must survive an interruption, which a tmp +
/// rename at the end would lose) in whole lines, every flush_every rows and
/// on flush(), close() or destruction: an interruption loses at most the last
/// flush_every - 1 rows and never leaves half a line.
class csv_writer {
public:
  /// Opens (truncates) path and writes the header.  Column names must be
  /// non-empty and free of commas, quotes and line breaks (nothing is quoted).
  csv_writer(const std::string& path, std::vector<std::string> columns, int flush_every = 1)
      : path_(path), columns_(std::move(columns)), flush_every_(flush_every) {
    if (columns_.empty()) throw std::invalid_argument("dbm csv_writer: no column for '" + path + "'");
    for (const auto& c : columns_)
      if (c.empty() || c.find_first_of(",\"\r\n") != std::string::npos)
        throw std::invalid_argument("dbm csv_writer: column name '" + c +
                                    "' is empty or holds a comma, quote or line break");
    if (flush_every_ < 1)
      throw std::invalid_argument("dbm csv_writer: flush_every = " + std::to_string(flush_every) +
                                  ", must be >= 1");
    file_.open(path_, std::ios::binary | std::ios::trunc);
    if (!file_) throw dbm::io_error("dbm csv_writer: cannot open '" + path_ + "' for writing");
    std::string header;
    for (std::size_t k = 0; k < columns_.size(); ++k) header += (k ? "," : "") + columns_[k];
    pending_ = header + '\n';
    flush();  // the header is on disk before the first (possibly long) step
  }

  csv_writer(const csv_writer&) = delete;
  csv_writer& operator=(const csv_writer&) = delete;
  csv_writer(csv_writer&&) = default;
  csv_writer& operator=(csv_writer&&) = default;

  ~csv_writer() {
    try {
      if (file_.is_open()) flush();
    } catch (...) {  // a destructor must not throw; close() reports errors
    }
  }

  /// Appends a row: exactly one value per column, all finite (else nothing of
  /// the row is written: std::invalid_argument for the count, std::runtime_error
  /// naming the column, the row (0 = first after the header) and the value).
  void row(std::initializer_list<double> values) { row(values.begin(), values.size()); }
  void row(const std::vector<double>& values) { row(values.data(), values.size()); }

  /// Writes the pending rows to the file now.
  void flush() {
    if (!file_.is_open()) throw dbm::io_error("dbm csv_writer: '" + path_ + "' is closed");
    if (!pending_.empty()) {
      file_.write(pending_.data(), static_cast<std::streamsize>(pending_.size()));
      pending_.clear();
      unflushed_ = 0;
    }
    file_.flush();
    if (!file_) throw dbm::io_error("dbm csv_writer: writing '" + path_ + "' failed (disk full?)");
  }

  void close() {
    flush();
    file_.close();
    if (!file_) throw dbm::io_error("dbm csv_writer: closing '" + path_ + "' failed");
  }

  const std::string& path() const { return path_; }
  const std::vector<std::string>& columns() const { return columns_; }
  long rows() const { return rows_; }

private:
  void row(const double* values, std::size_t count) {
    namespace io = dbm::detail::io;
    if (count != columns_.size())
      throw std::invalid_argument("dbm csv_writer: row " + std::to_string(rows_) + " of '" + path_ +
                                  "' has " + std::to_string(count) + " values for " +
                                  std::to_string(columns_.size()) + " columns");
    for (std::size_t k = 0; k < count; ++k)
      io::require_finite(values[k], "column '" + columns_[k] + "'",
                             "row " + std::to_string(rows_) + " (line " + std::to_string(rows_ + 2) +
                                 ") of '" + path_ + "'");
    for (std::size_t k = 0; k < count; ++k) {
      if (k) pending_ += ',';
      pending_ += io::format_value(values[k]);
    }
    pending_ += '\n';
    ++rows_;
    if (++unflushed_ >= flush_every_) flush();
  }

  std::string path_;
  std::vector<std::string> columns_;
  int flush_every_;
  std::ofstream file_;
  std::string pending_;
  int unflushed_ = 0;
  long rows_ = 0;
};

}  // namespace lattice
}  // namespace dbm
