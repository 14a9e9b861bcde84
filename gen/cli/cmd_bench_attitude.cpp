// boomtab bench-attitude: the telemetry path of `boomtab attitude` on one
// file (make bench-attitude: 10^6 rows at 10 Hz with gyro and ISO 8601
// times), as ratios against reading the same file's bytes in the same
// process (this machine is noisy), with each stage's wall and CPU time and
// the total against the goal (10^6 rows in < 10 s).  It measures and
// prints; the estimator's accuracy is checked by validate-attitude.
#include <chrono>
#include <cstdio>
#include <ctime>
#include <memory>
#include <string>

#include "attitude/estimate.hpp"
#include "cli/commands.hpp"
#include "io/files.hpp"
#include "model/spacecraft.hpp"

namespace boomtab::cli {

namespace {

struct Clock {
  std::chrono::steady_clock::time_point wall = std::chrono::steady_clock::now();
  std::clock_t cpu = std::clock();
};
struct Lap {
  double wall = 0, cpu = 0;
};
Lap since(const Clock& c) {
  return {std::chrono::duration<double>(std::chrono::steady_clock::now() - c.wall).count(),
          double(std::clock() - c.cpu) / CLOCKS_PER_SEC};
}

void run(const std::string& path, int repeats, double goal_s) {
  Lap bytes{1e300, 1e300}, parse{1e300, 1e300}, est{1e300, 1e300};
  size_t size = 0, rows = 0;
  // Best of `repeats` per stage: the least disturbed run of each.
  for (int r = 0; r < repeats; ++r) {
    Clock c0;
    const std::string text = io::read_file(path, 1ull << 32, "attitude telemetry");
    const Lap b = since(c0);
    Clock c1;
    const att::AttData d = att::read_att_text(text, path);
    const Lap p = since(c1);
    Clock c2;
    const att::Estimate e = att::estimate_attitude(d);
    const Lap s = since(c2);
    size = text.size();
    rows = d.size();
    if (e.segments.empty()) throw InputError("bench-attitude: no segment estimated");
    bytes = {std::min(bytes.wall, b.wall), std::min(bytes.cpu, b.cpu)};
    parse = {std::min(parse.wall, p.wall), std::min(parse.cpu, p.cpu)};
    est = {std::min(est.wall, s.wall), std::min(est.cpu, s.cpu)};
  }
  const Lap total{bytes.wall + parse.wall + est.wall, bytes.cpu + parse.cpu + est.cpu};
  std::printf("bench-attitude: %s, %zu rows, %.1f MB, best of %d\n", path.c_str(), rows, size / 1e6,
              repeats);
  std::printf("  %-28s %9s %9s %14s\n", "stage", "wall s", "CPU s", "x read bytes");
  auto row = [&](const char* what, const Lap& l) {
    std::printf("  %-28s %9.3f %9.3f %14.1f\n", what, l.wall, l.cpu, l.wall / bytes.wall);
  };
  row("read the file's bytes", bytes);
  row("parse (boomtab.att/1)", parse);
  row("estimate", est);
  row("total (attitude, no output)", total);
  const double per_million = 1e6 / std::max<size_t>(rows, 1);
  std::printf("  per 10^6 rows: %.2f s wall, %.2f s CPU (goal < %.0f s): %s\n",
              total.wall * per_million, total.cpu * per_million, goal_s,
              total.wall * per_million < goal_s ? "met" : "MISSED");
}

}  // namespace

void add_bench_attitude(CLI::App& app) {
  struct Args {
    std::string path;
    int repeats = 3;
    double goal = 10;
  };
  auto a = std::make_shared<Args>();
  auto* sub = app.add_subcommand(
      "bench-attitude", "time the attitude telemetry path (read, parse, estimate) as ratios");
  sub->add_option("--att", a->path, "telemetry file (boomtab.att/1)")->required();
  sub->add_option("--repeats", a->repeats, "runs; the best of each stage is shown")
      ->check(CLI::Range(1, 100));
  sub->add_option("--goal-s", a->goal, "goal per 10^6 rows, s");
  sub->callback([a] { run(a->path, a->repeats, a->goal); });
}

}  // namespace boomtab::cli
