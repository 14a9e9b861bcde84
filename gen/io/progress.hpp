// Progress of a long run on stderr, for commands that can take more than a
// few seconds (diagnose, the validations, table generation).  Silent for the
// first `quiet_s` seconds, so short runs print nothing; then a bar redrawn in
// place on a terminal, or a plain line every `line_every_s` seconds when
// stderr is a file or a pipe (logs stay readable).  step() may be called
// from any thread.
#pragma once
#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

namespace boomtab::io {

class Progress {
 public:
  // `what`: the label ("validate-locate"); `total`: the number of steps.
  Progress(std::string what, long total, double quiet_s = 3.0, double line_every_s = 10.0);
  ~Progress();  // finishes the line if anything was printed
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void step(long n = 1);  // n more steps done
  long done() const { return done_.load(); }

 private:
  void draw(long done, double elapsed, bool final);
  std::string what_;
  long total_;
  double quiet_s_, line_every_s_;
  bool tty_;
  std::chrono::steady_clock::time_point start_;
  std::atomic<long> done_{0};
  std::mutex mu_;
  double last_draw_ = -1e9;
  bool printed_ = false;
};

}  // namespace boomtab::io
