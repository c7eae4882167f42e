#pragma once
// Progress for long jobs: a redrawn bar with rate and ETA when stderr is a terminal, plain periodic log
// lines (every `interval_s` seconds) otherwise, so CI logs stay readable.
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace rvinav {

class Progress {
 public:
  Progress(std::string label, int64_t total, std::string unit = "it", double interval_s = 10.0);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void tick(int64_t n = 1);   // thread-safe
  void set_postfix(const std::string& text);  // e.g. "loss 0.42"
  void finish();              // prints the final line once
  int64_t done() const { return done_; }

 private:
  void draw(bool final_line);
  std::string label_, unit_, postfix_;
  int64_t total_, done_ = 0;
  double interval_s_;
  bool tty_, finished_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
  std::mutex mu_;
};

std::string format_duration(double seconds);  // "1h02m", "3m05s", "12.3s"

}  // namespace rvinav
