// A concise log and a progress line with ETA. Library code reports through a Log it is given;
// only the executable decides where the text goes.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace clastic {

enum class Verbosity { Quiet = 0, Normal = 1, Verbose = 2 };

class Log {
public:
  explicit Log(Verbosity v = Verbosity::Normal, std::FILE* out = stderr) : v_(v), out_(out) {}
  void info(const std::string& msg) const;
  void detail(const std::string& msg) const;
  void warn(const std::string& msg) const;
  [[nodiscard]] Verbosity verbosity() const { return v_; }
  [[nodiscard]] std::FILE* stream() const { return out_; }

private:
  Verbosity v_;
  std::FILE* out_;
};

/// Progress with ETA: redraws one line on a terminal, prints every 10 % otherwise.
class Progress {
public:
  Progress(const Log& log, std::string label, double total);
  void update(double done);
  void finish();

private:
  const Log& log_;
  std::string label_;
  double total_;
  bool tty_;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

} // namespace clastic
