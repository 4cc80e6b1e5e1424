// A one-line progress display on stderr that redraws in place on a terminal and stays quiet otherwise.
#ifndef THOR_CORE_PROGRESS_H_
#define THOR_CORE_PROGRESS_H_

#include <chrono>
#include <string>

namespace thor {

class ProgressLine {
 public:
  // `total` units of work (iterations, runs); `enabled` defaults to "stderr is a terminal".
  explicit ProgressLine(long total);
  ProgressLine(long total, bool enabled);
  ~ProgressLine();

  // Redraws "[done/total] text  elapsed  eta" if at least 0.2 s passed since the last draw.
  void Update(long done, const std::string& text);
  // Clears the line (call before printing other output).
  void Finish();

  double ElapsedSeconds() const;
  // Estimated seconds left, from the mean time per unit so far (negative when unknown).
  double SecondsLeft(long done) const;

 private:
  long total_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

// "1h02m", "3m05s", "12s".
std::string FormatDuration(double seconds);

}  // namespace thor

#endif  // THOR_CORE_PROGRESS_H_
