#include "io/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace boomtab::io {

Progress::Progress(std::string what, long total, double quiet_s, double line_every_s)
    : what_(std::move(what)),
      total_(std::max(total, 1L)),
      quiet_s_(quiet_s),
      line_every_s_(line_every_s),
      tty_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() {
  std::lock_guard<std::mutex> lock(mu_);
  if (printed_) {
    const double t =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    draw(done_.load(), t, true);
  }
}

void Progress::step(long n) {
  const long d = done_ += n;
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (t < quiet_s_) return;
  const double every = tty_ ? 0.2 : line_every_s_;
  if (t - last_draw_ < every && d < total_) return;
  std::unique_lock<std::mutex> lock(mu_, std::try_to_lock);
  if (!lock.owns_lock() || t - last_draw_ < every) return;  // another thread is drawing
  last_draw_ = t;
  draw(d, t, false);
}

void Progress::draw(long done, double elapsed, bool final) {
  const double frac = std::min(1.0, double(done) / double(total_));
  const double eta = done > 0 ? elapsed * (1.0 - frac) / frac : 0.0;
  if (tty_) {
    const int width = 30, fill = int(frac * width + 0.5);
    std::fprintf(stderr, "\r%s [%.*s%*s] %5.1f %% %ld/%ld  %.0f s, ~%.0f s left ", what_.c_str(),
                 fill, "##############################", width - fill, "", 100.0 * frac, done,
                 total_, elapsed, eta);
    if (final) std::fputc('\n', stderr);
  } else {
    std::fprintf(stderr, "%s: %ld/%ld (%.1f %%) after %.0f s%s\n", what_.c_str(), done, total_,
                 100.0 * frac, elapsed, final ? ", done" : "");
  }
  std::fflush(stderr);
  printed_ = true;
}

}  // namespace boomtab::io
