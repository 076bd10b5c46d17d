// What every dbm example program shares: the common command-line options, the
// summary.json of a run, and a progress line for long runs.
//
//   --quick        a small, fast run (each example says what it shrinks)
//   --seed N       seed of the specimen (and of any randomness)
//   --elements N   target number of elements (default: the example's own)
//   --threads N    OpenMP threads (default: OpenMP's, i.e. OMP_NUM_THREADS or all cores)
//   --out DIR      where the results go
//   --vtk-every K  a VTK snapshot every K steps (0: none)
//
// Examples without a lattice accept all of them and list the ones that have
// no effect under "unused_options" in their summary.
#pragma once

#include <dbm/lattice/integrator.hpp>
#include <dbm/lattice/output.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#ifdef _OPENMP
#include <omp.h>
#endif

#if defined(_WIN32)
#include <io.h>
#else
#include <unistd.h>
#endif

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace dbm {
namespace verify {}
namespace examples {
// The verification harnesses (include/dbm/verify/) are the programs' model:
// their names are reachable as dbm::examples:: too, beside the command line's.
using namespace verify;


struct common_options {
  bool quick = false;
  std::uint64_t seed = 1;
  int elements = 0;  ///< 0: the example's default
  int threads = 0;   ///< 0: OpenMP's default
  std::string out;
  int vtk_every = 0;  ///< 0: no VTK series
};

/// Says on stdout when a run's energy balance broke (its largest error over the
/// work supplied, lattice::energies::balance_error, above
/// lattice::balance_tolerance): its results do not count.  Returns whether it held.
inline bool report_energy_balance(double max_energy_error) {
  const bool holds = lattice::balance_holds(max_energy_error);
  if (!holds)
    std::printf("ENERGY BALANCE BROKEN: largest error %.3g of the supplied work (tolerance %.2g): these "
                "results do not count\n", max_energy_error, lattice::balance_tolerance);
  return holds;
}

/// Mean of the values (of seeds' results); NaN for none.
inline double mean(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m += x;
  return v.empty() ? std::nan("") : m / double(v.size());
}

/// Sample standard deviation (n - 1 in the denominator); 0 for fewer than two values.
inline double sample_stdev(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = mean(v);
  double q = 0;
  for (double x : v) q += (x - m) * (x - m);
  return std::sqrt(q / double(v.size() - 1));
}

/// The number of threads a parallel region will use (1 without OpenMP).
inline int threads_in_use() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

/// Adds the common options to app, writing into o; default_out is the default
/// of --out.  --threads calls omp_set_num_threads as soon as it is parsed (and
/// is accepted, with no effect, in a build without OpenMP).
inline void add_common_options(CLI::App& app, common_options& o, const std::string& default_out,
                               const std::string& quick_help = "a small, fast run") {
  o.out = default_out;
  app.add_flag("--quick", o.quick, quick_help);
  // CLI11 would wrap "-1" (and overflow) into a huge unsigned seed: refuse them.
  const CLI::Validator seed_check(
      [](std::string& v) -> std::string {
        const bool digits = !v.empty() && v.find_first_not_of("0123456789") == std::string::npos;
        if (!digits || v.size() > 20 || (v.size() == 20 && v > "18446744073709551615"))
          return "seed must be an integer in [0, 18446744073709551615], not " + v;
        return {};
      },
      "UINT64");
  app.add_option("--seed", o.seed, "seed of the specimen")->capture_default_str()->check(seed_check);
  app.add_option("--elements", o.elements, "target number of elements (default: the example's)")
      ->check(CLI::Range(1, 100000000));
  app.add_option_function<int>(
         "--threads",
         [&o](const int& n) {
           o.threads = n;
#ifdef _OPENMP
           omp_set_num_threads(n);
#endif
         },
         "OpenMP threads (default: OMP_NUM_THREADS or all cores)")
      ->check(CLI::Range(1, 4096));
  app.add_option("--out", o.out, "output directory")->capture_default_str();
  app.add_option("--vtk-every", o.vtk_every, "a VTK snapshot every K steps (0: none)")
      ->capture_default_str()
      ->check(CLI::Range(0, 2000000000));
}

/// The summary.json of a run: whatever the example sets, plus `elements`,
/// `beams`, `steps` and `dt`, which the example must set (null where they do
/// not apply, e.g. dt of a quasi-static run), and `wall_s`, the wall time from
/// construction to write().  Non-finite numbers are refused: nlohmann::json
/// would silently write them as null.
class summary {
public:
  summary() : start_(std::chrono::steady_clock::now()) {}

  /// Sets a top-level key (anything nlohmann::json takes).  Throws
  /// std::runtime_error, naming the key, for a NaN or an infinity in it.
  template <class V>
  summary& set(const std::string& key, const V& value) {
    nlohmann::json j = value;
    check_finite(j, key);
    json_[key] = std::move(j);
    return *this;
  }

  /// Records the common options and the thread count in use under "options".
  summary& set_options(const common_options& o) {
    return set("options", nlohmann::json{{"quick", o.quick},
                                         {"seed", o.seed},
                                         {"elements", o.elements},
                                         {"threads", o.threads},
                                         {"threads_in_use", threads_in_use()},
                                         {"out", o.out},
                                         {"vtk_every", o.vtk_every}});
  }

  /// The document itself, for what set() does not cover; write() checks it all.
  nlohmann::json& json() { return json_; }
  const nlohmann::json& json() const { return json_; }

  double wall_s() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

  /// Sets wall_s and writes dir/summary.json (dir created if needed) through
  /// tmp + rename.  Throws std::logic_error if a required key is missing and
  /// std::runtime_error for a non-finite number (naming its key; nothing is
  /// written then) or an I/O failure.  Returns the path written.
  std::string write(const std::string& dir) {
    for (const char* key : {"elements", "beams", "steps", "dt"})
      if (!json_.contains(key))
        throw std::logic_error(std::string("summary: the example did not set '") + key + "'");
    json_["wall_s"] = wall_s();
    check_finite(json_, "");
    std::filesystem::create_directories(dir);
    const std::string path = (std::filesystem::path(dir) / "summary.json").string();
    dbm::lattice::write_file_atomically(path, json_.dump(2) + '\n');
    return path;
  }

private:
  static void check_finite(const nlohmann::json& j, const std::string& where) {
    if (j.is_number_float() && !std::isfinite(j.get<double>()))
      throw std::runtime_error("summary: '" + where + "' is " + std::to_string(j.get<double>()) +
                               "; refusing to write a non-finite number");
    if (j.is_object())
      for (auto it = j.begin(); it != j.end(); ++it)
        check_finite(it.value(), where.empty() ? it.key() : where + "." + it.key());
    else if (j.is_array())
      for (std::size_t k = 0; k < j.size(); ++k) check_finite(j[k], where + "[" + std::to_string(k) + "]");
  }

  std::chrono::steady_clock::time_point start_;
  nlohmann::json json_ = nlohmann::json::object();
};

/// A progress line on stderr for long runs, at most every `every_s` seconds
/// (the first one only after every_s: a short run prints nothing): step,
/// strain and peak stress so far (both from the caller, in its units),
/// fraction done and estimated time left.  Shown only when stderr is a
/// terminal, where it redraws one line; in a log (CI, a pipe) it would be
/// hundreds of lines, so it is off there unless forced: when::always, or
/// DBM_PROGRESS=1 in the environment (DBM_PROGRESS=0 silences it on a
/// terminal too; the environment only overrides when::automatic).  Forced
/// into a log, it prints one line per report.
class progress {
public:
  enum class when { automatic, always, never };

  /// total_steps <= 0: unknown, no fraction nor time left.
  explicit progress(long total_steps, when w = when::automatic, double every_s = 2.0)
      : total_(total_steps), every_s_(every_s), start_(std::chrono::steady_clock::now()),
        last_(start_), terminal_(stderr_is_terminal()) {
    enabled_ = w == when::always || (w == when::automatic && terminal_);
    if (w == when::automatic)
      if (const char* e = std::getenv("DBM_PROGRESS")) enabled_ = std::string(e) != "0";
  }

  progress(const progress&) = delete;
  progress& operator=(const progress&) = delete;
  ~progress() { done(); }

  /// Cheap when nothing is due (one clock read): call it every step if need be.
  void update(long step, double strain, double peak_stress) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_).count() < every_s_) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    std::string line = "step " + std::to_string(step);
    if (total_ > 0)
      line += "/" + std::to_string(total_) + " (" + format("%.1f", 100.0 * double(step) / double(total_)) + "%)";
    line += "  strain " + format("%.4g", strain) + "  peak stress " + format("%.4g", peak_stress) +
            "  " + duration(elapsed) + " elapsed";
    if (total_ > 0 && step > 0 && step < total_)
      line += ", ~" + duration(elapsed * double(total_ - step) / double(step)) + " left";
    const int len = static_cast<int>(line.size());
    if (terminal_) {
      // Redraw in place; pad over the end of a longer previous line.
      std::fprintf(stderr, "\r%s%*s", line.c_str(), width_ > len ? width_ - len : 0, "");
      width_ = len;
    } else {
      std::fprintf(stderr, "%s\n", line.c_str());
    }
    std::fflush(stderr);
    drawn_ = true;
  }

  /// Ends the redrawn line (called by the destructor too).
  void done() {
    if (drawn_ && terminal_) std::fputc('\n', stderr);
    drawn_ = false;
  }

  bool enabled() const { return enabled_; }

private:
  static bool stderr_is_terminal() {
#if defined(_WIN32)
    return _isatty(_fileno(stderr)) != 0;
#else
    return isatty(fileno(stderr)) != 0;
#endif
  }
  static std::string format(const char* f, double v) {
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
  }
  static std::string duration(double s) {
    char b[48];
    if (s < 10) std::snprintf(b, sizeof b, "%.1f s", s);
    else if (s < 100) std::snprintf(b, sizeof b, "%.0f s", s);
    else if (s < 6000) std::snprintf(b, sizeof b, "%d min %02d s", int(s / 60), int(s) % 60);
    else std::snprintf(b, sizeof b, "%d h %02d min", int(s / 3600), int(s / 60) % 60);
    return b;
  }

  long total_;
  double every_s_;
  std::chrono::steady_clock::time_point start_, last_;
  bool terminal_, enabled_ = false, drawn_ = false;
  int width_ = 0;
};

/// --effects: the paper's model (all), the same without one of its effects
/// (docs/accuracy-cost.md, section "Effects"), with the printed closure
/// (docs/model.md section 7) or with the energy-conjugate law (section 4.1):
/// f(model{}) for the chosen one.
inline void add_effects_option(CLI::App& app, std::string& effects) {
  app.add_option("--effects", effects,
                 "all (paper), no_torsion, no_mode_II (no curvilinear excess), no_closure, "
                 "mode_I (damage and closure only), printed_closure (the paper's eq 13-14, which creates energy), "
                 "energy_conjugate (all, with the variant of the law that dissipates G~_f in every mode: "
                 "docs/model.md section 4.1)")
      ->capture_default_str()->check(CLI::IsMember(
          {"all", "no_torsion", "no_mode_II", "no_closure", "mode_I", "printed_closure", "energy_conjugate"}));
}

/// Extra: scene effects every variant keeps (planar, damage_factor for the plates).
template <unsigned Extra = 0, class F>
auto with_effects(const std::string& effects, F&& f) -> decltype(f(dbm::model<dbm::effect::all | Extra>{})) {
  namespace fx = dbm::effect;
  if (effects == "all") return f(dbm::model<fx::all | Extra>{});
  if (effects == "no_torsion") return f(dbm::model<fx::damage | fx::mode_II | fx::closure | Extra>{});
  if (effects == "no_mode_II") return f(dbm::model<fx::damage | fx::torsion | fx::closure | Extra>{});
  if (effects == "no_closure") return f(dbm::model<fx::damage | fx::mode_II | fx::torsion | Extra>{});
  if (effects == "mode_I") return f(dbm::model<fx::damage | fx::closure | Extra>{});
  if (effects == "printed_closure") return f(dbm::model<fx::all | fx::printed_closure | Extra>{});
  if (effects == "energy_conjugate") return f(dbm::model<fx::all | fx::energy_conjugate | Extra>{});
  if (effects == "friction") return f(dbm::model<fx::all | fx::friction | Extra>{});
  throw std::invalid_argument("--effects: unknown choice '" + effects + "'");
}

/// --friction MU: Coulomb friction on the closed faces (effect::friction,
/// docs/model.md section 7.1); 0 (default): none, the paper's model.
inline void add_friction_option(CLI::App& app, double& mu) {
  app.add_option("--friction", mu,
                 "Coulomb coefficient mu of the closed faces (0: none, the paper's model; > 0: the model with "
                 "effect::friction, docs/model.md section 7.1; with --effects all only)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
}

/// The with_effects choice for --effects E and --friction MU: E itself without
/// friction, "friction" (all + effect::friction) with it; friction on another
/// variant is refused (each combination is one more compiled model).
inline std::string effects_with_friction(const std::string& effects, double mu) {
  if (!(mu > 0)) return effects;
  if (effects != "all")
    throw std::invalid_argument("--friction: with --effects all only (given --effects " + effects + ")");
  return "friction";
}

}  // namespace examples
}  // namespace dbm
