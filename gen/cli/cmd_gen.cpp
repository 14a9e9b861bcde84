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
  sub->add_option("--knots-main-wire", opt->knots_main_wire, "Interior knots on the first rod");
  sub->add_flag("--no-c-source", *no_c, "Do not write the C source copy");
  sub->callback([=] {
    const Spacecraft sc = sc_path->empty() ? default_spacecraft() : load_spacecraft(*sc_path);
    for (double f : *fuels)
      if (!(f >= 0 && f <= 1))
        throw InputError("--fuel: fill fraction must be in [0, 1] (got " + std::to_string(f) + ")");
    for (double f : *fuels) {
      GenReport rep;
      const TableImage img = build_table(sc, f, *opt, &rep);
      const std::vector<uint8_t> bytes = table_bytes(img);
      const bool dir = out->empty() || out->back() == '/';
      const std::string stem = dir ? *out + table_stem(sc.name, f) : *out;
      write_file(stem + ".btab", bytes.data(), bytes.size());
      std::string sym = "boomtab_table_" + table_stem(sc.name, f);
      for (char& c : sym)
        if (!std::isalnum((unsigned char)c)) c = '_';
      if (!*no_c) {
        const std::string src = table_c_source(bytes, sym);
        write_file(stem + ".c", src.data(), src.size());
      }
      std::printf(
          "%s.btab  fuel %.2f  %zu bytes  tilt %.2e deg  cm %.2e m  inertia %.2e rel  (%d solves, "
          "%.2f s)\n",
          stem.c_str(), f, bytes.size(), rep.budget.tilt_deg, rep.budget.cm_m,
          rep.budget.inertia_rel, rep.solves, rep.seconds);
    }
  });
}

}  // namespace boomtab::cli
