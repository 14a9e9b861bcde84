// boomtab bench: iteration counts, time per full solve and true error of the
// three outer solvers, as ratios to the plain method measured in the same
// run. boomtab sweep-robustness: all three over the robustness grid, every
// failure with its state and reason, and the eigen-analysis of the outer map
// that explains where the paper's accelerated method breaks down.
// Benchmarks measure and print; the assertions live in tests/gen/test_solvers.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "cli/common.hpp"
#include "cli/bench_lib.hpp"
#include "cli/commands.hpp"
#include "cli/data_dir.hpp"
#include "calibrate/paper.hpp"
#include "model/sample_states.hpp"

namespace boomtab::cli {
namespace {

constexpr Solver kSolvers[3] = {Solver::Plain, Solver::Aitken, Solver::Fast};

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
double maximum(const std::vector<double>& v) {
  return v.empty() ? NAN : *std::max_element(v.begin(), v.end());
}

Spacecraft load(const std::string& path) {
  return path.empty() ? default_spacecraft() : load_spacecraft(path);
}

// The 1e-12 rad reference: our Newton solver run to 1e-12 (its quadratic
// tail leaves far less); the bench cross-checks it against the plain
// iteration run to a 1e-14 rad step on a subsample.
MassProps reference(const Spacecraft& sc, const State& st) {
  SolveOptions o;
  o.solver = Solver::Fast;
  o.tol_rad = 1e-12;
  return solve(sc, st, o);
}

struct Run {
  bool ok = false;
  std::string reason;  // what() after the state, when !ok
  MassProps mp;
  double us = 0;       // median time per full solve
  double err_mas = 0;  // |MPA - reference|
};

std::string reason_of(const std::string& what) {
  const size_t p = what.find("): ");
  return p == std::string::npos ? what : what.substr(p + 3);
}

Run run_one(const Spacecraft& sc, const State& st, Solver s, int repeats, const MassProps* ref) {
  Run r;
  SolveOptions o;
  o.solver = s;
  std::vector<double> t;
  for (int k = 0; k < std::max(1, repeats); ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    try {
      r.mp = solve(sc, st, o);
      r.ok = true;
    } catch (const ConvergenceError& e) {
      r.ok = false;
      r.reason = reason_of(e.what());
      return r;
    }
    t.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  r.us = median(t);
  if (ref) r.err_mas = angle_between(r.mp.mpa, ref->mpa) / kMasRad;
  return r;
}

void bench_set(const Spacecraft& sc, const char* name, const std::vector<State>& states,
               int repeats) {
  std::vector<std::vector<Run>> runs(3, std::vector<Run>(states.size()));
  for (size_t i = 0; i < states.size(); ++i) {
    const MassProps ref = reference(sc, states[i]);
    for (int s = 0; s < 3; ++s) runs[s][i] = run_one(sc, states[i], kSolvers[s], repeats, &ref);
  }
  std::printf("\n%s: %zu states, %d timed repeats per solve\n", name, states.size(), repeats);
  std::printf("%-7s %6s %8s %6s %8s %6s %9s %7s %11s %11s\n", "solver", "failed", "inner", "ratio",
              "outer", "ratio", "us/solve", "ratio", "err med mas", "err max mas");
  double base[3] = {0, 0, 0};
  for (int s = 0; s < 3; ++s) {
    std::vector<double> in, out, us, err;
    int failed = 0;
    for (const Run& r : runs[s]) {
      if (!r.ok) {
        ++failed;
        continue;
      }
      in.push_back(r.mp.inner_iterations);
      out.push_back(r.mp.outer_iterations);
      us.push_back(r.us);
      err.push_back(r.err_mas);
    }
    const double m[3] = {median(in), median(out), median(us)};
    if (s == 0) std::copy(m, m + 3, base);
    std::printf("%-7s %6d %8.1f %6.3f %8.1f %6.3f %9.2f %7.4f %11.3g %11.3g\n",
                solver_name(kSolvers[s]), failed, m[0], m[0] / base[0], m[1], m[1] / base[1], m[2],
                m[2] / base[2], median(err), maximum(err));
  }
  // Per-state ratios of our inner iterations (the goal is per state).
  std::vector<double> rp, ra;
  int over = 0, over_plain_max = 0;
  for (size_t i = 0; i < states.size(); ++i) {
    if (!runs[2][i].ok) continue;
    const double f = runs[2][i].mp.inner_iterations;
    bool miss = false;
    if (runs[0][i].ok) rp.push_back(f / runs[0][i].mp.inner_iterations), miss |= rp.back() > 0.1;
    if (runs[1][i].ok) ra.push_back(f / runs[1][i].mp.inner_iterations), miss |= ra.back() > 0.5;
    if (miss) ++over, over_plain_max = std::max(over_plain_max, runs[0][i].mp.inner_iterations);
  }
  std::printf(
      "per state, fast/plain inner: median %.4f, worst %.4f; fast/aitken inner: median %.4f, worst "
      "%.4f "
      "(%zu states where aitken converged)\n",
      median(rp), maximum(rp), median(ra), maximum(ra), ra.size());
  std::printf("states over the per-state goal (<= 1/10 plain, <= 1/2 aitken): %d", over);
  if (over) std::printf(" (plain needs at most %d inner iterations on them)", over_plain_max);
  std::printf("\n");
}

void cross_check_reference(const Spacecraft& sc, const std::vector<State>& states) {
  double worst = 0;
  for (const State& st : states) {
    SolveOptions o;
    o.solver = Solver::Plain;
    o.tol_rad = 1e-14;
    o.max_outer = 100000;
    worst = std::max(worst, angle_between(solve(sc, st, o).mpa, reference(sc, st).mpa));
  }
  std::printf(
      "reference (fast at 1e-12 rad) vs plain run to a 1e-14 rad step, %zu states: max %.3g mas\n",
      states.size(), worst / kMasRad);
}

// ---------------------------------------------------------------- sweep
// The plain iteration's error near the fixed point obeys e_{k+1} = G e_k.
// Component-wise Aitken (Eqs. 27-33) assumes each of x, y decays as one
// geometric series; replaying the paper's procedure on this linear model
// shows whether the breakdown is explained by the two eigenmodes of G alone.
struct Modes {
  std::complex<double> l1, l2;  // |l1| >= |l2|
  double axis_angle_deg = 0;    // dominant eigenvector's angle from the nearest of x, y
  bool opposed = false;         // in x or y the two modes' shares of e_i have opposite signs
  bool linear_aitken_fails = false;
};

Modes outer_modes(const Eigen::Matrix2d& G, const Eigen::Vector2d& pstar, double tol) {
  Modes m;
  Eigen::EigenSolver<Eigen::Matrix2d> es(G);
  m.l1 = es.eigenvalues()[0];
  m.l2 = es.eigenvalues()[1];
  int i1 = 0;
  if (std::abs(m.l2) > std::abs(m.l1)) {
    std::swap(m.l1, m.l2);
    i1 = 1;
  }
  if (m.l1.imag() == 0) {
    Eigen::Vector2d v = es.eigenvectors().col(i1).real().normalized();
    const double a = std::atan2(std::fabs(v.y()), std::fabs(v.x())) * kDeg;
    m.axis_angle_deg = std::min(a, 90 - a);
    // From p = 0 the error is -p*; its share in mode m adds
    // c_m (l_m - 1) l_m^(i-1) u_m to e_i (Eq. 27). Opposite signs in a
    // component make e_{i+1}/e_i pass through 1 or through a pole.
    const Eigen::Matrix2d V = es.eigenvectors().real();
    const Eigen::Vector2d c = V.partialPivLu().solve(-pstar);
    for (int k = 0; k < 2; ++k) {
      const double a0 = c[0] * (es.eigenvalues()[0].real() - 1) * V(k, 0);
      const double a1 = c[1] * (es.eigenvalues()[1].real() - 1) * V(k, 1);
      if (a0 * a1 < 0) m.opposed = true;
    }
  } else {
    m.axis_angle_deg = NAN;  // complex pair: no real eigendirection
  }
  // Replay run_aitken's step pattern on g(p) = p* + G (p - p*) from p = 0.
  auto g = [&](const Eigen::Vector2d& p) -> Eigen::Vector2d { return pstar + G * (p - pstar); };
  Eigen::Vector2d w(0, 0);
  int k = 0;
  auto normal = [&]() {
    ++k;
    const Eigen::Vector2d n = g(w);
    const bool done = (n - w).norm() < tol;
    w = n;
    return done;
  };
  for (int i = 0; i < 2; ++i)
    if (normal()) return m;
  while (k < 2000) {
    const Eigen::Vector2d w0 = w;
    if (normal()) return m;
    const Eigen::Vector2d w1 = w;
    if (normal()) return m;
    const Eigen::Vector2d w2 = w;
    for (int c = 0; c < 2; ++c) {
      const double alpha = (w2[c] - w1[c]) / (w1[c] - w0[c]);
      const double x = (w2[c] - alpha * w1[c]) / (1 - alpha);
      if (!std::isfinite(alpha) || !std::isfinite(x) || std::fabs(alpha) >= 1) {
        m.linear_aitken_fails = true;
        return m;
      }
      w[c] = x;
    }
  }
  m.linear_aitken_fails = true;
  return m;
}

struct SolverTally {
  int run = 0, failed = 0, over_bound = 0;
  std::map<std::string, int> reasons;
  std::vector<std::string> failures;  // "state: reason"
  std::vector<double> inner;
  double worst_err_mas = 0;
};

// A failure reason without the numbers, for the count by reason.
std::string reason_class(const std::string& r) {
  const size_t p = r.find(" (");
  std::string c = p == std::string::npos ? r : r.substr(0, p);
  const size_t q = c.find(" after ");
  return q == std::string::npos ? c : c.substr(0, q);
}

void sweep_robustness(const Spacecraft& sc, int list_max) {
  const std::vector<State> grid = robustness_grid(sc);
  SolverTally t[3];
  const int outer_bound[3] = {SolveOptions{}.max_outer, SolveOptions{}.max_outer, 40};
  int goal_over = 0, goal_plain_max = 0;
  // Modes of the outer map, by whether aitken converged.
  struct ModeTally {
    int n = 0, complex_pair = 0, opposed = 0, linear_fails = 0;
    std::vector<double> l1, ratio, angle;
  } mt[2];
  for (const State& st : grid) {
    const MassProps ref = reference(sc, st);
    Run r[3];
    for (int s = 0; s < 3; ++s) {
      r[s] = run_one(sc, st, kSolvers[s], 1, &ref);
      SolverTally& T = t[s];
      ++T.run;
      if (!r[s].ok) {
        ++T.failed;
        ++T.reasons[reason_class(r[s].reason)];
        T.failures.push_back(describe_state(st) + ": " + r[s].reason);
        continue;
      }
      T.inner.push_back(r[s].mp.inner_iterations);
      T.worst_err_mas = std::max(T.worst_err_mas, r[s].err_mas);
      if (r[s].mp.outer_iterations > outer_bound[s]) ++T.over_bound;
    }
    if (r[2].ok && r[0].ok) {
      const int f = r[2].mp.inner_iterations;
      if (10 * f > r[0].mp.inner_iterations || (r[1].ok && 2 * f > r[1].mp.inner_iterations)) {
        ++goal_over;
        goal_plain_max = std::max(goal_plain_max, r[0].mp.inner_iterations);
      }
    }
    const Eigen::Matrix2d G = outer_map_jacobian(sc, st, ref);
    const Modes m = outer_modes(G, ref.mpa.head<2>(), SolveOptions{}.tol_rad);
    ModeTally& M = mt[r[1].ok ? 0 : 1];
    ++M.n;
    if (m.l1.imag() != 0) ++M.complex_pair;
    if (m.linear_aitken_fails) ++M.linear_fails;
    if (m.opposed) ++M.opposed;
    M.l1.push_back(std::abs(m.l1));
    M.ratio.push_back(std::abs(m.l2) / std::abs(m.l1));
    if (std::isfinite(m.axis_angle_deg)) M.angle.push_back(m.axis_angle_deg);
  }
  std::printf(
      "robustness grid: %zu states (each boom 0, 0.25, 0.5, 0.99 severed or undeployed, or 1; fill "
      "0, 0.3, 1)\n",
      grid.size());
  std::printf("%-7s %6s %7s %11s %10s %12s %14s\n", "solver", "run", "failed", "over bound",
              "max inner", "median inner", "worst err mas");
  for (int s = 0; s < 3; ++s) {
    const SolverTally& T = t[s];
    std::printf("%-7s %6d %7d %11d %10.0f %12.1f %14.3g\n", solver_name(kSolvers[s]), T.run,
                T.failed, T.over_bound, maximum(T.inner), median(T.inner), T.worst_err_mas);
  }
  std::printf("outer-iteration bounds: plain %d, aitken %d, fast %d\n", outer_bound[0],
              outer_bound[1], outer_bound[2]);
  std::printf(
      "fast over the per-state goal (<= 1/10 plain and <= 1/2 aitken inner iterations): %d states, "
      "in all of them plain needs <= %d inner iterations\n",
      goal_over, goal_plain_max);
  for (int s = 0; s < 3; ++s) {
    const SolverTally& T = t[s];
    if (!T.failed) continue;
    std::printf("\n%s failures by reason:\n", solver_name(kSolvers[s]));
    for (const auto& kv : T.reasons) std::printf("  %6d  %s\n", kv.second, kv.first.c_str());
    const int n = std::min<int>(list_max, (int)T.failures.size());
    if (n)
      std::printf("%s failures, first %d of %zu:\n", solver_name(kSolvers[s]), n,
                  T.failures.size());
    for (int i = 0; i < n; ++i) std::printf("  %s\n", T.failures[i].c_str());
  }
  std::printf("\nouter map G = dg/dp at the fixed point (eigenvalues l1, l2 with |l1| >= |l2|):\n");
  std::printf("%-10s %6s %8s %10s %11s %11s %15s %14s\n", "aitken", "states", "complex", "med |l1|",
              "med |l2/l1|", "med angle", "modes opposed", "linear replay");
  for (int k = 0; k < 2; ++k) {
    const ModeTally& M = mt[k];
    std::printf("%-10s %6d %8d %10.4f %11.3f %10.1f° %15d %9d fail\n", k ? "failed" : "converged",
                M.n, M.complex_pair, median(M.l1), median(M.ratio), median(M.angle), M.opposed,
                M.linear_fails);
  }
  std::printf(
      "(angle: dominant eigenvector from the nearest axis; modes opposed: in x or y the two modes' "
      "shares of\n"
      " e_i have opposite signs; linear replay: the paper's procedure run on p* + G (p - p*) from "
      "p = 0)\n");
}

}  // namespace

void add_bench(CLI::App& app) {
  auto* b = app.add_subcommand(
      "bench", "Benchmark the outer solvers (ratios to the plain method, same run)");
  auto sc_path = std::make_shared<std::string>();
  auto n = std::make_shared<int>(1000);
  auto seed = std::make_shared<unsigned>(1);
  auto repeats = std::make_shared<int>(5);
  b->add_option("--spacecraft", *sc_path, "Spacecraft description (default: built-in)");
  b->add_option("--states", *n, "Number of random boom states")->check(integer_in(1, 1000000));
  b->add_option("--seed", *seed, "Seed of the random states")->check(integer_in(0, 4294967295LL));
  auto table = std::make_shared<std::string>();
  b->add_option("--table", *table,
                "Table for the C library timings (default: fuel 0.3 in the data directory)");
  b->add_option("--repeats", *repeats, "Timed repeats of each solve (the median is kept)")
      ->check(integer_in(1, 1000));
  b->callback([=] {
    const Spacecraft sc = load(*sc_path);
    const std::vector<State> t1 = table1_states(sc), rnd = random_boom_states(sc, *n, *seed);
    std::printf(
        "boomtab bench: medians over states; ratios are to the plain method in this run; true "
        "error is\n"
        "|MPA - reference| with the reference converged to 1e-12 rad\n");
    bench_set(sc, "Table 1", t1, *repeats);
    bench_set(sc, "random boom states", rnd, *repeats);
    std::vector<State> sub = t1;
    for (int i = 0; i < std::min<int>(50, (int)rnd.size()); ++i) sub.push_back(rnd[i]);
    std::printf("\n");
    cross_check_reference(sc, sub);
    bench_library(sc, table->empty() ? default_table_path("bench", 0.3) : *table);
  });

  auto* r = app.add_subcommand(
      "sweep-robustness", "Run the three outer solvers over the robustness grid of boom states");
  auto r_path = std::make_shared<std::string>();
  auto list = std::make_shared<int>(10);
  r->add_option("--spacecraft", *r_path, "Spacecraft description (default: built-in)");
  r->add_option("--list", *list,
                "List at most this many failures per solver (all are counted by reason)")
      ->check(integer_in(0, 1000000));
  r->callback([=] { sweep_robustness(load(*r_path), *list); });
}

}  // namespace boomtab::cli
