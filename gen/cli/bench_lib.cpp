// The C library's share of `boomtab bench`: forward and inverse table
// evaluation against the full model solve, and table generation time,
// measured in the same run (absolute times on a shared machine mean little;
// the ratios are the result).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <vector>

#include "boomtab.h"
#include "cli/bench_lib.hpp"
#include "tables/table_file.hpp"
#include "tables/build_table.hpp"
#include "locate/two_boom.hpp"

namespace boomtab::cli {

namespace {
using Clock = std::chrono::steady_clock;

template <class F>
double median_ns_per_op(F&& f, int ops, int runs = 7) {
  std::vector<double> t;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = Clock::now();
    f();
    t.push_back(std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / ops);
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}
volatile double g_sink;

// Medians of ns per operation, and of each operation's ratio to the last
// one, over `runs` rounds in which every operation runs once; and the
// fastest round of each.
struct Rounds {
  double ns[4], ratio[4], best[4];  // best: the fastest round (least disturbed)
};
Rounds interleaved_rounds(const std::function<void()> ops[], const int per_op[], int k, int runs) {
  std::vector<std::vector<double>> t(k), q(k);
  for (int r = 0; r < runs; ++r) {
    std::vector<double> now(k);
    for (int i = 0; i < k; ++i) {
      const auto t0 = Clock::now();
      ops[i]();
      now[i] = std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / per_op[i];
      t[i].push_back(now[i]);
    }
    for (int i = 0; i < k; ++i) q[i].push_back(now[i] / now[k - 1]);
  }
  Rounds out{};
  for (int i = 0; i < k; ++i) {
    std::sort(t[i].begin(), t[i].end());
    std::sort(q[i].begin(), q[i].end());
    out.ns[i] = t[i][t[i].size() / 2];
    out.best[i] = t[i].front();
    out.ratio[i] = q[i][q[i].size() / 2];
  }
  return out;
}
// The inputs of the fast operations: n one-boom states (library and model
// form) and PHI values to invert, drawn with a fixed seed.
struct Inputs {
  std::vector<bt_state> states;
  std::vector<State> model_states;
  std::vector<double> phis;
};

Inputs make_inputs(const Spacecraft& sc, const bt_table& t, int n) {
  Inputs in;
  in.states.resize(n);
  in.model_states.resize(n);
  in.phis.resize(n);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < n; ++i) {
    bt_state& s = in.states[i];
    bt_state_init(&s, t.boom_count);
    const unsigned k = unsigned(i % t.boom_count);
    s.boom[k].fraction = u(rng);
    s.boom[k].mode = (i / 4) % 2;
    in.model_states[i] = intact_state(sc, t.fuel_fraction);
    in.model_states[i].booms[k] = {s.boom[k].fraction,
                                   s.boom[k].mode ? BoomMode::Undeployed : BoomMode::Severed};
    double dy = 0;
    bt_curve_eval(&t, 0, BT_MODE_SEVERED, BT_Q_PHI, u(rng) * t.boom[0].length_m, &in.phis[i], &dy);
  }
  return in;
}

// bt_eval, bt_invert, bt_table_load and the full solve, timed in
// interleaved rounds so a change of load on the shared machine hits all of
// them alike; each ratio is the median of the per-round ratios.
Rounds time_fast_ops(const Spacecraft& sc, const bt_table& t,
                     const std::vector<unsigned char>& bytes, const Inputs& in) {
  const int n = int(in.states.size()), m = 300;
  const double sigma = 2 * 0.003 / 3 * M_PI / 180;
  bt_eval_result r;
  bt_invert_result ir;
  const std::function<void()> ops[4] = {[&] {
                                          for (int i = 0; i < n; ++i) {
                                            bt_eval(&t, &in.states[i], &r);
                                            g_sink = r.mpa[0];
                                          }
                                        },
                                        [&] {
                                          for (int i = 0; i < n; ++i) {
                                            bt_invert(&t, 0, BT_MODE_SEVERED, in.phis[i], sigma,
                                                      &ir);
                                            g_sink = ir.x_m;
                                          }
                                        },
                                        [&] {
                                          for (int i = 0; i < 50; ++i) {
                                            bt_table tt;
                                            g_sink = bt_table_load(&tt, bytes.data(), bytes.size());
                                          }
                                        },
                                        [&] {
                                          for (int i = 0; i < m; ++i)
                                            g_sink = solve(sc, in.model_states[i]).mpa[0];
                                        }};
  const int per_op[4] = {n, n, 50, m};
  return interleaved_rounds(ops, per_op, 4, 9);
}

// Break location: one bt_locate call (16 hypotheses scanned) on a mid-boom
// break, one two-boom hypothesis on the full model, and every two-boom
// hypothesis (6 pairs x 4 mode pairs) in the library; ns each.
struct LocateTimes {
  double single, pair_model, pairs_library;
};
LocateTimes time_locate(const Spacecraft& sc, const bt_table& t) {
  const State st0 = intact_state(sc, t.fuel_fraction);
  State st1 = st0;
  st1.booms[0].fraction = 0.5;
  const Vector3d mb = solve(sc, st0).mpa, ma = solve(sc, st1).mpa;
  bt_locate_options lo;
  bt_locate_options_init(&lo);
  lo.fuel_fraction = t.fuel_fraction;
  const bt_table* tp = &t;
  bt_locate_result lr;
  const double loc_ns = median_ns_per_op(
      [&] {
        for (int i = 0; i < 20; ++i) {
          bt_locate(&tp, 1, mb.data(), ma.data(), &lo, &lr);
          g_sink = lr.candidate[0].x_m;
        }
      },
      20, 5);
  st1.booms[2].fraction = 0.7;
  TwoBoomObservation obs;
  obs.before = mb;
  obs.after = {solve(sc, st1).mpa};
  TwoBoomOptions to;
  to.fuel = t.fuel_fraction;
  to.fuel_sigma = 0.01;
  const double pair_ns = median_ns_per_op(
      [&] {
        g_sink = locate_pair(sc, obs, to, {0, 2, BoomMode::Severed, BoomMode::Severed}).x_m(0);
      },
      1, 3);
  static bt_pair_candidate cand;  // 11 KB: not on the stack
  lo.fuel_sigma = 0.01;
  const double pairs_ns = median_ns_per_op(
      [&] {
        for (uint32_t i = 0; i < t.boom_count; i++)
          for (uint32_t j = i + 1; j < t.boom_count; j++)
            for (uint32_t m = 0; m < 4; m++) {
              if (bt_locate_pair(&tp, 1, mb.data(), obs.after[0].data(), &lo, i, m / 2, j, m % 2,
                                 &cand) != BT_OK)
                throw InputError("library bench: bt_locate_pair failed on " +
                                 std::string(t.spacecraft_name));
              g_sink = cand.x_m[0];
            }
      },
      1, 5);
  return {loc_ns, pair_ns, pairs_ns};
}

}  // namespace

// A table that cannot be read is an error of the command (the top-level
// handler reports it), not a benchmark that quietly prints nothing.
void bench_library(const Spacecraft& sc, const std::string& table_path) {
  std::vector<unsigned char> bytes;
  bt_table t;
  load_table_file("library bench", table_path, bytes, &t);
  const Rounds rounds = time_fast_ops(sc, t, bytes, make_inputs(sc, t, 2000));
  const double eval_ns = rounds.ns[0], inv_ns = rounds.ns[1], load_ns = rounds.ns[2];
  const double solve_ns = rounds.ns[3];
  const LocateTimes lt = time_locate(sc, t);
  const double loc_ns = lt.single, pair_ns = lt.pair_model, pairs_ns = lt.pairs_library;
  const auto g0 = Clock::now();
  GenReport rep;
  build_table(sc, t.fuel_fraction, GenOptions{}, &rep);
  const double gen_s = std::chrono::duration<double>(Clock::now() - g0).count();
  const double per16k = 16384.0 / double(bytes.size());

  std::printf("\nC library on %s (%zu bytes), same run:\n", table_path.c_str(), bytes.size());
  std::printf("  %-34s %10s %14s  %s\n", "operation", "ns/op", "ratio to solve", "goal (issue 15)");
  std::printf("  %-34s %10.0f %14.4f  <= 1/80 = 0.0125 of a solve, <= 100 ns (best round %.0f)\n",
              "bt_eval (one boom shortened)", eval_ns, rounds.ratio[0], rounds.best[0]);
  std::printf("  %-34s %10.0f %14.4f\n", "bt_invert (PHI -> X, interval)", inv_ns, rounds.ratio[1]);
  std::printf("  %-34s %10.0f %14.4f\n", "bt_table_load (validate, CRC)", load_ns, rounds.ratio[2]);
  std::printf("  %-34s %10.0f %14.4f  <= 10 us (best round %.0f)\n", "bt_table_load per 16 KiB",
              load_ns * per16k, rounds.ratio[2] * per16k, rounds.best[2] * per16k);
  std::printf("  %-34s %10.0f %14.4f\n", "bt_locate (16 hypotheses, 1 table)", loc_ns,
              loc_ns / solve_ns);
  std::printf("  %-34s %10.0f %14.4f\n", "two-boom, one pair+modes (model)", pair_ns,
              pair_ns / solve_ns);
  std::printf("  %-34s %10.0f %14.4f  < 20 ms; %.1f x faster than the model's\n",
              "bt_locate_pair, all pairs+modes", pairs_ns, pairs_ns / solve_ns,
              pair_ns * 4.0 * t.boom_count * (t.boom_count - 1) / 2.0 / pairs_ns);
  std::printf("  %-34s %10.0f %14.4f\n", "full model solve (fast solver)", solve_ns, 1.0);
  std::printf("  table generation for one fuel state: %.2f s (%d model solves; goal < 1 s)\n",
              gen_s, rep.solves);
}

}  // namespace boomtab::cli
