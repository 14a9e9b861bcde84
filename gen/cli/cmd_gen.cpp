// boomtab gen: write tables (binary .btab and C source) for fuel states.
//
// --out is a directory (an existing one, or any name ending in '/', created
// if missing), a file stem DIR/NAME (writes NAME.btab and NAME.c) or a .btab
// file name, the last two for one fuel state.  Every output path is known and
// checked before any table is built: each stays in the output directory,
// and two outputs with one name (fuels 0.301 and 0.304 both give f0.30) are
// refused.  The tables are built first and written last, as one set
// (io::AtomicFiles: all replaced or none), in a directory locked against
// other boomtab runs (io::DirLock).
#include <cmath>
#include <cstdio>
#include <sys/stat.h>

#include "cli/common.hpp"
#include "cli/commands.hpp"
#include "io/files.hpp"
#include "io/progress.hpp"
#include "tables/build_table.hpp"
#include "tables/table_write.hpp"

namespace boomtab::cli {

namespace {

struct Output {
  double fuel;
  std::string stem;  // path without the extension
};

struct Plan {
  std::string dir;  // where every output goes
  std::vector<Output> outputs;
};

bool is_directory(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// Knot counts per part kind and the refinement's size cap.
void add_knot_options(CLI::App* sub, GenOptions& o, const std::shared_ptr<bool>& no_refine) {
  sub->add_option("--knots-main-wire", o.knots_main_wire, "Interior knots on the first rod")
      ->capture_default_str()
      ->check(integer_in(0, 1000));
  sub->add_option("--knots-thin-wire", o.knots_thin_wire, "Interior knots on every later rod")
      ->capture_default_str()
      ->check(integer_in(0, 1000));
  sub->add_option("--knots-cylinder", o.knots_cylinder, "Interior knots on every cylinder")
      ->capture_default_str()
      ->check(integer_in(0, 1000));
  sub->add_option("--knots-sphere", o.knots_sphere, "Interior knots on every sphere")
      ->capture_default_str()
      ->check(integer_in(0, 1000));
  sub->add_option("--max-knots", o.max_knots,
                  "Size cap of the refinement: knots per boom (it adds knots where a budget is "
                  "missed)")
      ->capture_default_str()
      ->check(integer_in(1, 100000));
  sub->add_flag("--no-refine", *no_refine, "Do not add knots where a budget is missed");
}

// The measured budget against its goals; a missed goal stops `gen` before
// the table is written, naming the quantity, boom, mode and X.
void print_budget(const std::string& stem, const TableImage& img, size_t bytes,
                  const GenReport& rep, const GenOptions& opt) {
  size_t single = 0;
  for (const BoomSection& s : img.booms)
    single += boom_section_bytes(s.knots_m.size(), s.part_ends_m.size());
  std::printf("%s.btab  fuel %.2f  %zu bytes (single-break sections %zu B)  %d solves, %.2f s\n",
              stem.c_str(), img.fuel_fraction, bytes, single, rep.solves, rep.seconds);
  BudgetGoals goals = opt.goals;
  if (!img.compact_pairs.empty()) {
    goals.pair_tilt_deg = std::min(goals.pair_tilt_deg, opt.compact.tilt_goal_deg);
    int r_max = 0;
    for (int r : rep.compact_ranks) r_max = std::max(r_max, r);
    std::printf("  compact pair grids: %zu (every pair, both modes), rank <= %d, %zu B\n",
                img.compact_pairs.size(), r_max, compact_pairs_bytes(img));
  }
  std::printf(
      "%s",
      budget_text(rep.peaks, goals, !img.pairs.empty() || !img.compact_pairs.empty()).c_str());
  for (size_t k = 0; k < rep.knots_added.size(); ++k)
    if (rep.knots_added[k])
      std::printf("  boom %zu: %d knots added where the error peaked (%zu in all)\n", k + 1,
                  rep.knots_added[k], img.booms[k].knots_m.size());
  if (rep.met()) return;
  std::string what;
  for (const auto& m : rep.misses) what += (what.empty() ? "" : "; ") + m;
  throw InputError("gen: " + stem + ".btab not written: budget missed" +
                   (opt.refine ? " with at most " + std::to_string(opt.max_knots) +
                                     " knots per boom (--max-knots)"
                               : std::string(" (--no-refine)")) +
                   ": " + what);
}

std::string fuel_text(double f) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", f);
  return b;
}

Plan plan_outputs(const std::string& out, const std::string& name,
                  const std::vector<double>& fuels) {
  if (out.empty()) throw InputError("--out: empty; give a directory, a file stem or a .btab name");
  Plan p;
  const bool dir = out.back() == '/' || is_directory(out);
  if (dir) {
    p.dir = out;
    while (p.dir.size() > 1 && p.dir.back() == '/') p.dir.pop_back();
    for (double f : fuels) {
      const std::string base = table_stem(name, f);
      // The spacecraft name is checked at load; this keeps every output in
      // the directory whatever the rules for names become.
      if (base.find('/') != std::string::npos || base[0] == '.')
        throw InputError("--out: the file name " + base + " would leave " + p.dir);
      p.outputs.push_back({f, (p.dir == "/" ? "" : p.dir) + "/" + base});
    }
  } else {
    const bool btab = out.size() > 5 && out.compare(out.size() - 5, 5, ".btab") == 0;
    const std::string stem = btab ? out.substr(0, out.size() - 5) : out;
    if (io::base_name(stem).empty() || io::base_name(out) == ".btab")
      throw InputError("--out: " + out + " names no file");
    if (fuels.size() != 1)
      throw InputError("--out: " + out + " is one " + (btab ? "file" : "file stem") + " but " +
                       std::to_string(fuels.size()) +
                       " fuel states were asked for; give a directory (ending in /) instead");
    p.dir = io::dir_name(stem);
    p.outputs.push_back({fuels[0], stem});
  }
  // Two fuel states whose file names coincide would overwrite each other.
  for (size_t i = 0; i < p.outputs.size(); ++i)
    for (size_t k = 0; k < i; ++k)
      if (p.outputs[i].stem == p.outputs[k].stem)
        throw InputError("--fuel: " + fuel_text(p.outputs[k].fuel) + " and " +
                         fuel_text(p.outputs[i].fuel) + " would both be written to " +
                         p.outputs[i].stem + ".btab (file names hold the fill fraction to two " +
                         "decimals)");
  for (const Output& o : p.outputs)
    for (const char* ext : {".btab", ".c"})
      if (is_directory(o.stem + ext))
        throw InputError("--out: " + o.stem + ext + " is a directory, not a file to write");
  if (dir)
    for (const Output& o : p.outputs)
      if (std::fabs(o.fuel * 100 - std::round(o.fuel * 100)) > 1e-9)
        std::fprintf(stderr,
                     "boomtab: gen: note: fill fraction %s is named by two decimals in %s.btab "
                     "(the table holds %s)\n",
                     fuel_text(o.fuel).c_str(), o.stem.c_str(), fuel_text(o.fuel).c_str());
  return p;
}

}  // namespace

void add_gen(CLI::App& app) {
  auto* sub = app.add_subcommand("gen", "Generate tables for one or more fuel states");
  auto sc_path = std::make_shared<std::string>();
  auto fuel_items = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>("tables/");
  auto opt = std::make_shared<GenOptions>();
  auto no_c = std::make_shared<bool>(false);
  sub->add_option("--spacecraft", *sc_path, "Spacecraft description (default: the shipped one)")
      ->check(non_empty());
  sub->add_option("--fuel", *fuel_items,
                  "Fuel fill fractions in [0, 1]: several values, or lists like 0.1,0.2")
      ->required()
      ->expected(1, 1000)
      ->check(number_list());
  sub->add_option("--out", *out,
                  "Output directory (an existing one, or ending in /: created if missing), or "
                  "for one fuel state a file stem DIR/NAME or a file NAME.btab")
      ->capture_default_str();
  sub->add_flag("--pairs", opt->pairs,
                "Also tabulate two booms shortened at once (optional section)");
  sub->add_flag("--compact-pairs", opt->compact_pairs,
                "Also tabulate the tilt of every pair of booms shortened at once, in both modes, "
                "as compact low-rank grids (FORMAT.md sec. 4b)");
  auto no_refine = std::make_shared<bool>(false);
  add_knot_options(sub, *opt, no_refine);
  sub->add_flag("--no-c-source", *no_c, "Do not write the C source copy");
  sub->callback([=] {
    const Spacecraft sc = sc_path->empty() ? default_spacecraft() : load_spacecraft(*sc_path);
    const std::vector<double> fuels = parse_fuel_list(*fuel_items, "--fuel");
    const Plan plan = plan_outputs(*out, sc.name, fuels);
    const OutputDir dir("gen", plan.dir);
    opt->refine = !*no_refine;

    // Every table is built and its budget checked before any is written: a
    // missed goal writes nothing.
    std::vector<std::vector<uint8_t>> bytes;
    io::Progress progress("gen", static_cast<long>(fuels.size()));
    for (const Output& o : plan.outputs) {
      GenReport rep;
      const TableImage img = build_table(sc, o.fuel, *opt, &rep);
      bytes.push_back(table_bytes(img));
      print_budget(o.stem, img, bytes.back().size(), rep, *opt);
      progress.step();
    }
    io::AtomicFiles files;
    for (size_t i = 0; i < plan.outputs.size(); ++i) {
      const Output& o = plan.outputs[i];
      files.add(o.stem + ".btab", bytes[i]);
      if (!*no_c) {
        std::string sym = "boomtab_table_" + table_stem(sc.name, o.fuel);
        for (char& c : sym)
          if (!std::isalnum((unsigned char)c)) c = '_';
        files.add(o.stem + ".c", table_c_source(bytes[i], sym));
      }
    }
    files.commit();
  });
}

}  // namespace boomtab::cli
