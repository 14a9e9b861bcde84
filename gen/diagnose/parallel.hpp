// Work spread over threads for the diagnosis: f(0) .. f(n-1), each index
// once. An exception thrown by f on any thread stops the remaining work and
// is rethrown on the caller's thread (a thread that throws would otherwise
// end the process with std::terminate).
#pragma once
#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace boomtab::diag {

template <class F>
void parallel_for(long n, int threads, F f) {
  std::atomic<long> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr first;
  std::mutex mu;
  auto work = [&]() {
    for (long i; !stop && (i = next++) < n;) {
      try {
        f(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!first) first = std::current_exception();
        stop = true;
      }
    }
  };
  const int t = int(std::min<long>(std::max(1, threads), std::max(1L, n)));
  if (t <= 1) {
    work();
  } else {
    std::vector<std::thread> pool;
    for (int k = 0; k < t; ++k) pool.emplace_back(work);
    for (auto& th : pool) th.join();
  }
  if (first) std::rethrow_exception(first);
}

}  // namespace boomtab::diag
