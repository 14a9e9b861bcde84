// boomtab gen: write tables (binary .btab and C source) for fuel states.
#include <cstdio>
#include <fstream>

#include "cli/common.hpp"
#include "cli/commands.hpp"
#include "tables/build_table.hpp"
#include "tables/table_write.hpp"

namespace boomtab::cli {

namespace {
void write_file(const std::string& path, const void* data, size_t n) {
  std::ofstream f(path, std::ios::binary);
  f.write(static_cast<const char*>(data), std::streamsize(n));
  if (!f) throw InputError(path + ": cannot write");
}
// Knot counts per part kind and the refinement's size cap.
void add_knot_options(CLI::App* sub, GenOptions& o, const std::shared_ptr<bool>& no_refine) {
  sub->add_option("--knots-main-wire", o.knots_main_wire, "Interior knots on the first rod")
      ->capture_default_str();
  sub->add_option("--knots-thin-wire", o.knots_thin_wire, "Interior knots on every later rod")
      ->capture_default_str();
  sub->add_option("--knots-cylinder", o.knots_cylinder, "Interior knots on every cylinder")
      ->capture_default_str();
  sub->add_option("--knots-sphere", o.knots_sphere, "Interior knots on every sphere")
      ->capture_default_str();
  sub->add_option("--max-knots", o.max_knots,
                  "Size cap of the refinement: knots per boom (it adds knots where a budget is "
                  "missed)")
      ->capture_default_str();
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
  std::printf("%s", budget_text(rep.peaks, opt.goals, !img.pairs.empty()).c_str());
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

}  // namespace

void add_gen(CLI::App& app) {
  auto* sub = app.add_subcommand("gen", "Generate tables for one or more fuel states");
  auto sc_path = std::make_shared<std::string>();
  auto fuels = std::make_shared<std::vector<double>>();
  auto out = std::make_shared<std::string>("tables/");
  auto opt = std::make_shared<GenOptions>();
  auto no_c = std::make_shared<bool>(false);
  sub->add_option("--spacecraft", *sc_path, "Spacecraft description (default: built-in MMS-like)");
  sub->add_option("--fuel", *fuels, "Fuel fill fractions in [0, 1]")->required()->expected(1, 1000);
  sub->add_option("--out", *out, "Output directory (ends with /) or file stem for one fuel state");
  sub->add_flag("--pairs", opt->pairs,
                "Also tabulate two booms shortened at once (optional section)");
  auto no_refine = std::make_shared<bool>(false);
  add_knot_options(sub, *opt, no_refine);
  sub->add_flag("--no-c-source", *no_c, "Do not write the C source copy");
  sub->callback([=] {
    const Spacecraft sc = sc_path->empty() ? default_spacecraft() : load_spacecraft(*sc_path);
    for (double f : *fuels)
      if (!(f >= 0 && f <= 1))
        throw InputError("--fuel: fill fraction must be in [0, 1] (got " + std::to_string(f) + ")");
    opt->refine = !*no_refine;
    for (double f : *fuels) {
      GenReport rep;
      const TableImage img = build_table(sc, f, *opt, &rep);
      const std::vector<uint8_t> bytes = table_bytes(img);
      const bool dir = out->empty() || out->back() == '/';
      const std::string stem = dir ? *out + table_stem(sc.name, f) : *out;
      print_budget(stem, img, bytes.size(), rep, *opt);
      write_file(stem + ".btab", bytes.data(), bytes.size());
      std::string sym = "boomtab_table_" + table_stem(sc.name, f);
      for (char& c : sym)
        if (!std::isalnum((unsigned char)c)) c = '_';
      if (!*no_c) {
        const std::string src = table_c_source(bytes, sym);
        write_file(stem + ".c", src.data(), src.size());
      }
    }
  });
}

}  // namespace boomtab::cli
