#include "clastic/core/log.hpp"

#include <fmt/format.h>

#include <unistd.h>

namespace clastic {

void Log::info(const std::string& msg) const {
  if (v_ >= Verbosity::Normal) fmt::print(out_, "{}\n", msg);
}
void Log::detail(const std::string& msg) const {
  if (v_ >= Verbosity::Verbose) fmt::print(out_, "  {}\n", msg);
}
void Log::warn(const std::string& msg) const {
  fmt::print(out_, "warning: {}\n", msg);
}

Progress::Progress(const Log& log, std::string label, double total)
    : log_(log), label_(std::move(label)), total_(total > 0 ? total : 1),
      tty_(isatty(fileno(log.stream())) != 0), start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

void Progress::update(double done) {
  if (log_.verbosity() == Verbosity::Quiet) return;
  const auto now = std::chrono::steady_clock::now();
  const double frac = std::min(1.0, std::max(0.0, done / total_));
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double eta = frac > 0 ? elapsed * (1 - frac) / frac : 0;
  if (tty_) {
    if (std::chrono::duration<double>(now - last_draw_).count() < 0.2 && frac < 1) return;
    last_draw_ = now;
    fmt::print(log_.stream(), "\r{}: {:5.1f} %  elapsed {:.1f} s  ETA {:.1f} s   ", label_,
               100 * frac, elapsed, eta);
    std::fflush(log_.stream());
  } else {
    // A log file gets one line per new decile: the fraction of a stage can step back (it is
    // the largest of several stop criteria's estimates), and a line per wobble is noise.
    const int decile = static_cast<int>(frac * 10);
    if (decile <= last_decile_) return;
    last_decile_ = decile;
    fmt::print(log_.stream(), "{}: {:3.0f} %  elapsed {:.1f} s  ETA {:.1f} s\n", label_, 100 * frac,
               elapsed, eta);
  }
}

void Progress::finish() {
  update(total_);
  if (tty_ && log_.verbosity() != Verbosity::Quiet) fmt::print(log_.stream(), "\n");
}

} // namespace clastic
