// Output of a lattice run (lattice/output.hpp): the VTK files of a damaged
// lattice read back with a small XML reader (counts, every array's values),
// the .pvd collection, the CSV writer, tmp + rename, and the refusal of NaN.
#include <dbm/lattice/integrator.hpp>
#include <dbm/lattice/output.hpp>

#include "grid_lattice.hpp"
#include "support.hpp"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <locale>
#include <map>
#include <random>
#include <sstream>

namespace fs = std::filesystem;

namespace {

// ---- a small XML reader: enough for the files written here, and strict about
// well-formedness (every element closed, by its own name).
struct xml_node {
  std::string name;
  std::map<std::string, std::string> attr;
  std::string text;
  std::vector<xml_node> children;

  const xml_node& child(const std::string& n) const {
    for (const auto& c : children)
      if (c.name == n) return c;
    FAIL("no <" << n << "> in <" << name << ">");
    throw std::logic_error("unreachable");
  }
  std::vector<const xml_node*> all(const std::string& n) const {
    std::vector<const xml_node*> r;
    for (const auto& c : children)
      if (c.name == n) r.push_back(&c);
    return r;
  }
  /// The DataArray named n among the children.
  const xml_node& array(const std::string& n) const {
    for (const auto& c : children)
      if (c.name == "DataArray" && c.attr.count("Name") && c.attr.at("Name") == n) return c;
    FAIL("no DataArray '" << n << "' in <" << name << ">");
    throw std::logic_error("unreachable");
  }
  std::vector<double> numbers() const {
    std::istringstream is(text);
    is.imbue(std::locale::classic());
    std::vector<double> v;
    for (std::string tok; is >> tok;) {
      std::istringstream t(tok);
      t.imbue(std::locale::classic());
      double x;
      t >> x;
      REQUIRE_MESSAGE(!t.fail(), "not a number: '" << tok << "'");
      v.push_back(x);
    }
    return v;
  }
  long long number_attr(const std::string& n) const { return std::stoll(attr.at(n)); }
};

class xml_reader {
public:
  explicit xml_reader(std::string s) : s_(std::move(s)) {}

  xml_node document() {
    skip_space();
    if (s_.compare(p_, 5, "<?xml") == 0) {
      p_ = s_.find("?>", p_);
      REQUIRE(p_ != std::string::npos);
      p_ += 2;
    }
    skip_space();
    xml_node root = element();
    skip_space();
    REQUIRE_MESSAGE(p_ == s_.size(), "text after the root element");
    return root;
  }

private:
  void skip_space() {
    while (p_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[p_]))) ++p_;
  }
  std::string name() {
    const std::size_t b = p_;
    while (p_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[p_])) || s_[p_] == '_' ||
                              s_[p_] == ':' || s_[p_] == '-'))
      ++p_;
    REQUIRE_MESSAGE(p_ > b, "expected a name at offset " << b);
    return s_.substr(b, p_ - b);
  }
  static std::string unescape(const std::string& v) {
    std::string r;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (v[i] != '&') {
        r += v[i];
        continue;
      }
      const std::size_t e = v.find(';', i);
      const std::string ent = v.substr(i + 1, e - i - 1);
      r += ent == "amp" ? '&' : ent == "lt" ? '<' : ent == "gt" ? '>' : ent == "quot" ? '"' : '\'';
      i = e;
    }
    return r;
  }
  xml_node element() {
    REQUIRE(s_[p_] == '<');
    ++p_;
    xml_node n;
    n.name = name();
    for (;;) {
      skip_space();
      if (s_.compare(p_, 2, "/>") == 0) {
        p_ += 2;
        return n;
      }
      if (s_[p_] == '>') {
        ++p_;
        break;
      }
      const std::string a = name();
      REQUIRE(s_[p_] == '=');
      REQUIRE(s_[p_ + 1] == '"');
      const std::size_t e = s_.find('"', p_ + 2);
      REQUIRE(e != std::string::npos);
      REQUIRE_MESSAGE(!n.attr.count(a), "attribute " << a << " twice");
      n.attr[a] = unescape(s_.substr(p_ + 2, e - p_ - 2));
      p_ = e + 1;
    }
    for (;;) {
      const std::size_t lt = s_.find('<', p_);
      REQUIRE_MESSAGE(lt != std::string::npos, "<" << n.name << "> is never closed");
      n.text += s_.substr(p_, lt - p_);
      p_ = lt;
      if (s_.compare(p_, 2, "</") == 0) {
        p_ += 2;
        const std::string closing = name();
        REQUIRE_MESSAGE(closing == n.name, "<" << n.name << "> closed by </" << closing << ">");
        skip_space();
        REQUIRE(s_[p_] == '>');
        ++p_;
        return n;
      }
      n.children.push_back(element());
    }
  }
  std::string s_;
  std::size_t p_ = 0;
};

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  REQUIRE_MESSAGE(f.good(), "cannot read " << p);
  std::ostringstream os;
  os << f.rdbuf();
  return os.str();
}

xml_node read_xml(const fs::path& p) { return xml_reader(slurp(p)).document(); }

/// A fresh directory, removed at the end of the test.
struct scratch_dir {
  fs::path path;
  scratch_dir() {
    std::random_device rd;
    path = fs::temp_directory_path() /
           ("dbm_test_output_" + std::to_string(rd()) + "_" + std::to_string(rd()));
    fs::create_directories(path);
  }
  ~scratch_dir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
  bool has_tmp() const {
    for (const auto& e : fs::recursive_directory_iterator(path))
      if (e.path().extension() == ".tmp") return true;
    return false;
  }
};

dbm::lattice::material concrete() {
  return {30e9, 0.2, dbm::make_damage_parameters(60.0, 1e-4, 5.0)};
}

// Tension of a 3 x 3 x 6 grid (bottom clamped, top pulled at 2 m/s) until some
// beams are broken while others are partly damaged: every case of D is written.
template <class T>
dbm::lattice::integrator<T> damaged_lattice(const dbm_test::grid_lattice& g) {
  dbm::lattice::integrator<T> lat(g, concrete());
  std::vector<int> bottom, top;
  for (int y = 0; y < g.ny; ++y)
    for (int x = 0; x < g.nx; ++x) bottom.push_back(g.index(x, y, 0)), top.push_back(g.index(x, y, g.nz - 1));
  lat.clamp(lat.add_group("bottom", bottom));
  lat.impose_velocity(lat.add_group("top", top), dbm::lattice::dof::z, 2.0);
  while (lat.broken_count() < 3 && lat.steps() < 200000) lat.run(10);
  REQUIRE(lat.broken_count() >= 3);
  return lat;
}

template <class T>
double beam_D(const dbm::damaging_beam<T>& b) {
  return b.damage.broken ? 1.0 : 1.0 - double(b.damage.one_minus_D);
}

}  // namespace

TEST_CASE_TEMPLATE("write_vtk: two PolyData files whose arrays read back exactly", T, float, double) {
  const dbm_test::grid_lattice g(3, 3, 6);
  const auto lat = damaged_lattice<T>(g);
  const int n = lat.element_count(), nb = lat.beam_count();
  int partly = 0;
  for (const auto& b : lat.beams()) partly += !b.damage.broken && b.damage.one_minus_D < T(1);
  REQUIRE(partly > 0);  // intact, partly damaged and broken beams are all in the files

  scratch_dir dir;
  std::vector<double> radius(g.radius);
  for (int i = 0; i < n; ++i) radius[i] *= 1 + 1e-3 * i;  // distinct values: order is checked
  const auto files = dbm::lattice::write_vtk(dir / "snap.vtp", lat, radius);
  CHECK(files.elements == dir / "snap_elements.vtp");
  CHECK(files.beams == dir / "snap_beams.vtp");
  CHECK_FALSE(dir.has_tmp());

  SUBCASE("elements: points, verts, radius, damage, velocity") {
    const xml_node doc = read_xml(files.elements);
    CHECK(doc.name == "VTKFile");
    CHECK(doc.attr.at("type") == "PolyData");
    const xml_node& piece = doc.child("PolyData").child("Piece");
    CHECK(piece.number_attr("NumberOfPoints") == n);
    CHECK(piece.number_attr("NumberOfVerts") == n);
    CHECK(piece.number_attr("NumberOfLines") == 0);
    CHECK(piece.all("CellData").empty());

    const auto x = piece.child("Points").child("DataArray").numbers();
    const xml_node& pd = piece.child("PointData");
    const auto r = pd.array("radius").numbers(), dmg = pd.array("damage").numbers();
    const auto v = pd.array("velocity").numbers();
    CHECK(pd.array("velocity").attr.at("NumberOfComponents") == "3");
    REQUIRE(x.size() == 3u * n);
    REQUIRE(v.size() == 3u * n);
    REQUIRE(r.size() == std::size_t(n));
    REQUIRE(dmg.size() == std::size_t(n));
    std::vector<double> sum(n, 0.0);
    std::vector<int> deg(n, 0);
    for (const auto& b : lat.beams()) {
      sum[b.bond.i] += beam_D(b), sum[b.bond.j] += beam_D(b);
      ++deg[b.bond.i], ++deg[b.bond.j];
    }
    double max_damage = 0;
    for (int i = 0; i < n; ++i) {
      CAPTURE(i);
      for (int k = 0; k < 3; ++k) {
        CHECK(x[3 * i + k] == double(lat.positions()[i][k]));
        CHECK(v[3 * i + k] == double(lat.velocities()[i][k]));
      }
      CHECK(r[i] == radius[i]);
      CHECK(dmg[i] == sum[i] / deg[i]);
      max_damage = std::max(max_damage, dmg[i]);
    }
    CHECK(max_damage > 0);
    const xml_node& verts = piece.child("Verts");
    const auto conn = verts.array("connectivity").numbers(), off = verts.array("offsets").numbers();
    REQUIRE(conn.size() == std::size_t(n));
    REQUIRE(off.size() == std::size_t(n));
    for (int i = 0; i < n; ++i) CHECK((conn[i] == i && off[i] == i + 1));
  }

  SUBCASE("beams: the same points, lines, D and broken") {
    const xml_node doc = read_xml(files.beams);
    const xml_node& piece = doc.child("PolyData").child("Piece");
    CHECK(piece.number_attr("NumberOfPoints") == n);
    CHECK(piece.number_attr("NumberOfVerts") == 0);
    CHECK(piece.number_attr("NumberOfLines") == nb);
    CHECK(piece.all("PointData").empty());
    const auto x = piece.child("Points").child("DataArray").numbers();
    REQUIRE(x.size() == 3u * n);
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) CHECK(x[3 * i + k] == double(lat.positions()[i][k]));
    const xml_node& lines = piece.child("Lines");
    const auto conn = lines.array("connectivity").numbers(), off = lines.array("offsets").numbers();
    const xml_node& cd = piece.child("CellData");
    const auto D = cd.array("D").numbers(), broken = cd.array("broken").numbers();
    REQUIRE(conn.size() == 2u * nb);
    REQUIRE(off.size() == std::size_t(nb));
    REQUIRE(D.size() == std::size_t(nb));
    REQUIRE(broken.size() == std::size_t(nb));
    int n_broken = 0;
    for (int b = 0; b < nb; ++b) {
      CAPTURE(b);
      const auto& beam = lat.beams()[b];
      CHECK(conn[2 * b] == beam.bond.i);
      CHECK(conn[2 * b + 1] == beam.bond.j);
      CHECK(off[b] == 2 * (b + 1));
      CHECK(D[b] == beam_D(beam));
      CHECK(broken[b] == (beam.damage.broken ? 1 : 0));
      if (beam.damage.broken) CHECK(D[b] == 1.0);
      n_broken += broken[b] == 1;
    }
    CHECK(n_broken == lat.broken_count());
  }
}

TEST_CASE("write_vtk replaces a previous snapshot through tmp + rename") {
  const dbm_test::grid_lattice g(2, 2, 2);
  dbm::lattice::integrator<double> lat(g, concrete());
  scratch_dir dir;
  const auto files = dbm::lattice::write_vtk(dir / "s", lat, g.radius);
  lat.set_velocity(0, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d::Zero());
  dbm::lattice::write_vtk(dir / "s", lat, g.radius);
  const auto v = read_xml(files.elements).child("PolyData").child("Piece").child("PointData")
                     .array("velocity").numbers();
  CHECK(v[0] == 1);
  CHECK(v[2] == 3);
  CHECK_FALSE(dir.has_tmp());
  CHECK(std::distance(fs::directory_iterator(dir.path), fs::directory_iterator{}) == 2);
}

namespace {
// Any type with the integrator's accessors can be written: here, to put a NaN
// into a beam's damage, which the integrator itself never exposes.
struct fake_lattice {
  std::vector<Eigen::Vector3d> x, v;
  std::vector<dbm::damaging_beam<double>> b;
  int element_count() const { return int(x.size()); }
  int beam_count() const { return int(b.size()); }
  const std::vector<Eigen::Vector3d>& positions() const { return x; }
  const std::vector<Eigen::Vector3d>& velocities() const { return v; }
  const std::vector<dbm::damaging_beam<double>>& beams() const { return b; }
};
}  // namespace

TEST_CASE("write_vtk refuses NaN and infinity, naming the array, the index and the value") {
  const dbm_test::grid_lattice g(2, 2, 2);
  dbm::lattice::integrator<double> lat(g, concrete());
  scratch_dir dir;
  const auto files = dbm::lattice::write_vtk(dir / "s", lat, g.radius);
  const std::string before_e = slurp(files.elements), before_b = slurp(files.beams);
  auto message = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "(nothing thrown)";
  };

  SUBCASE("a NaN velocity: the previous files stay intact") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    lat.set_velocity(5, Eigen::Vector3d(0, nan, 0), Eigen::Vector3d::Zero());
    const std::string m = message([&] { dbm::lattice::write_vtk(dir / "s", lat, g.radius); });
    CAPTURE(m);
    CHECK(m.find("velocity[1]") != std::string::npos);
    CHECK(m.find("element 5") != std::string::npos);
    CHECK(m.find("nan") != std::string::npos);
    CHECK(slurp(files.elements) == before_e);
    CHECK(slurp(files.beams) == before_b);
  }
  SUBCASE("an infinite radius: no file is created") {
    auto r = g.radius;
    r[7] = std::numeric_limits<double>::infinity();
    const std::string m = message([&] { dbm::lattice::write_vtk(dir / "new", lat, r); });
    CAPTURE(m);
    CHECK(m.find("radius of element 7 is inf") != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "new_elements.vtp"));
    CHECK_FALSE(fs::exists(dir / "new_beams.vtp"));
  }
  SUBCASE("a NaN damage of a beam") {
    fake_lattice f{lat.positions(), lat.velocities(), lat.beams()};
    f.b[3].damage.one_minus_D = std::numeric_limits<double>::quiet_NaN();
    const std::string m = message([&] { dbm::lattice::write_vtk(dir / "s", f, g.radius); });
    CAPTURE(m);
    CHECK(m.find("D of beam 3") != std::string::npos);
    CHECK(slurp(files.beams) == before_b);
  }
  SUBCASE("a radius per element, or an error") {
    auto r = g.radius;
    r.pop_back();
    CHECK_THROWS_AS(dbm::lattice::write_vtk(dir / "s", lat, r), std::invalid_argument);
  }
  CHECK_FALSE(dir.has_tmp());
}

TEST_CASE("pvd_writer: a valid collection after every add") {
  scratch_dir dir;
  const std::string path = dir / "series.pvd";
  dbm::lattice::pvd_writer pvd(path);
  CHECK(read_xml(path).child("Collection").children.empty());  // valid before any snapshot
  const std::vector<std::pair<double, std::string>> entries{
      {0.0, "a_0.vtp"}, {1.5e-6, "a_1.vtp"}, {0.1 + 0.2, "b & <c>.vtp"}};
  for (std::size_t k = 0; k < entries.size(); ++k) {
    pvd.add(entries[k].first, entries[k].second);
    const xml_node doc = read_xml(path);
    CHECK(doc.attr.at("type") == "Collection");
    const auto sets = doc.child("Collection").all("DataSet");
    REQUIRE(sets.size() == k + 1);
    for (std::size_t e = 0; e <= k; ++e) {
      CHECK(std::stod(sets[e]->attr.at("timestep")) == entries[e].first);  // full precision
      CHECK(sets[e]->attr.at("file") == entries[e].second);
    }
    CHECK_FALSE(dir.has_tmp());
  }
  const std::string before = slurp(path);
  CHECK_THROWS_AS(pvd.add(0.3, "x.vtp"), std::runtime_error);  // not after 0.1 + 0.2
  CHECK_THROWS_AS(pvd.add(std::numeric_limits<double>::quiet_NaN(), "x.vtp"), std::runtime_error);
  CHECK(slurp(path) == before);
  CHECK(pvd.size() == 3);
}

TEST_CASE("vtk_series: snapshots named by step, two collections") {
  const dbm_test::grid_lattice g(2, 2, 3);
  dbm::lattice::integrator<double> lat(g, concrete());
  scratch_dir dir;
  dbm::lattice::vtk_series series(dir / "vtk", "run");
  series.write(lat, g.radius);
  lat.run(7);
  const auto files = series.write(lat, g.radius);
  CHECK(files.beams == (dir.path / "vtk" / "run_000000007_beams.vtp").string());
  for (const char* kind : {"elements", "beams"}) {
    const xml_node doc = read_xml(dir / ("vtk/run_" + std::string(kind) + ".pvd"));
    const auto sets = doc.child("Collection").all("DataSet");
    REQUIRE(sets.size() == 2);
    CHECK(sets[0]->attr.at("file") == "run_000000000_" + std::string(kind) + ".vtp");
    CHECK(sets[1]->attr.at("file") == "run_000000007_" + std::string(kind) + ".vtp");
    CHECK(std::stod(sets[1]->attr.at("timestep")) == lat.time());
    for (const auto* s : sets) CHECK(fs::exists(dir.path / "vtk" / s->attr.at("file")));
  }
  CHECK_FALSE(dir.has_tmp());
}

TEST_CASE("csv_writer: header, full-precision rows, flushed every N rows, refusals") {
  scratch_dir dir;
  const std::string path = dir / "curve.csv";
  auto lines = [&] {
    std::vector<std::string> r;
    std::istringstream is(slurp(path));
    for (std::string l; std::getline(is, l);) r.push_back(l);
    return r;
  };
  {
    dbm::lattice::csv_writer csv(path, {"strain", "stress_Pa", "D"}, 3);
    CHECK(lines() == std::vector<std::string>{"strain,stress_Pa,D"});  // header on disk at once
    csv.row({0.1, 1.0 / 3.0, 0});
    csv.row({1e-300, -2.5e9, 0.5});
    CHECK(lines().size() == 1);  // 2 rows pending
    csv.row({std::nextafter(1.0, 2.0), 4.1e6, 1});
    CHECK(lines().size() == 4);  // flushed at the third

    const double nan = std::numeric_limits<double>::quiet_NaN();
    try {
      csv.row({1, nan, 2});
      FAIL("no exception");
    } catch (const std::runtime_error& e) {
      const std::string m = e.what();
      CAPTURE(m);
      CHECK(m.find("column 'stress_Pa'") != std::string::npos);
      CHECK(m.find("row 3") != std::string::npos);
      CHECK(m.find("nan") != std::string::npos);
    }
    CHECK_THROWS_AS(csv.row({1, 2}), std::invalid_argument);
    CHECK_THROWS_AS(csv.row({-std::numeric_limits<double>::infinity(), 1, 2}), std::runtime_error);
    CHECK(csv.rows() == 3);  // refused rows are not written, not even in part
    csv.row(std::vector<double>{7, 8, 9});
  }  // the destructor writes the pending row
  const auto l = lines();
  REQUIRE(l.size() == 5);
  const std::vector<std::vector<double>> expected{
      {0.1, 1.0 / 3.0, 0}, {1e-300, -2.5e9, 0.5}, {std::nextafter(1.0, 2.0), 4.1e6, 1}, {7, 8, 9}};
  for (std::size_t r = 0; r < expected.size(); ++r) {
    std::istringstream is(l[r + 1]);
    is.imbue(std::locale::classic());
    for (std::size_t c = 0; c < 3; ++c) {
      double v;
      char comma;
      is >> v;
      if (c < 2) is >> comma;
      CHECK(v == expected[r][c]);  // bit-identical: max_digits10
    }
  }
  CHECK_THROWS_AS(dbm::lattice::csv_writer(dir / "bad.csv", {"a,b"}), std::invalid_argument);
  CHECK_THROWS_AS(dbm::lattice::csv_writer(dir / "bad.csv", {}), std::invalid_argument);
  CHECK_THROWS_AS(dbm::lattice::csv_writer(dir / "no/such/dir/x.csv", {"a"}), std::runtime_error);
}
