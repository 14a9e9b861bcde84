// Pieces the break-location Monte-Carlo studies share (validate-locate's
// single-boom and two-boom parts, locate-plots): trials spread over
// threads, the median of a sample, and a noisy MPA observation.
#pragma once
#include <algorithm>
#include <atomic>
#include <cmath>
#include <random>
#include <thread>
#include <vector>

#include <Eigen/Dense>

namespace boomtab {

// Runs f(0) .. f(n - 1) on `threads` threads (at least one), each index once.
template <class F>
void parallel_for(int n, int threads, F f) {
  std::atomic<int> next{0};
  auto work = [&]() {
    for (int i; (i = next++) < n;) f(i);
  };
  std::vector<std::thread> pool;
  for (int k = 0; k < std::max(1, threads); ++k) pool.emplace_back(work);
  for (auto& th : pool) th.join();
}

// Upper median (element n/2 of the sorted sample); NaN for an empty one.
inline double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// An observed MPA: the OCS tilt of m plus N(0, sigma) per axis, x drawn
// first (explicitly: the order of two draws inside one constructor call
// would be up to the compiler), as (tx, ty, 1).
inline Eigen::Vector3d noisy_mpa(const Eigen::Vector3d& m, std::mt19937_64& rng, double sigma) {
  std::normal_distribution<double> n(0.0, sigma);
  const double tx = m.x() / m.z() + n(rng);
  const double ty = m.y() / m.z() + n(rng);
  return Eigen::Vector3d(tx, ty, 1.0);
}

}  // namespace boomtab
