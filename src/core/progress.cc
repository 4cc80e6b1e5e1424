#include "thor/core/progress.h"

#include <unistd.h>

#include <cstdio>

namespace thor {

std::string FormatDuration(double seconds) {
  if (seconds < 0) return "?";
  const long s = static_cast<long>(seconds + 0.5);
  char buffer[32];
  if (s >= 3600)
    std::snprintf(buffer, sizeof(buffer), "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  else if (s >= 60)
    std::snprintf(buffer, sizeof(buffer), "%ldm%02lds", s / 60, s % 60);
  else
    std::snprintf(buffer, sizeof(buffer), "%lds", s);
  return buffer;
}

ProgressLine::ProgressLine(long total) : ProgressLine(total, ::isatty(STDERR_FILENO) == 1) {}

ProgressLine::ProgressLine(long total, bool enabled)
    : total_(total), enabled_(enabled), start_(std::chrono::steady_clock::now()), last_draw_() {}

ProgressLine::~ProgressLine() { Finish(); }

double ProgressLine::ElapsedSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

double ProgressLine::SecondsLeft(long done) const {
  if (done <= 0) return -1.0;
  return ElapsedSeconds() / static_cast<double>(done) * static_cast<double>(total_ - done);
}

void ProgressLine::Update(long done, const std::string& text) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && done < total_ && now - last_draw_ < std::chrono::milliseconds(200)) return;
  last_draw_ = now;
  drawn_ = true;
  std::fprintf(stderr, "\r\033[K[%ld/%ld] %s  elapsed %s  left %s", done, total_, text.c_str(),
               FormatDuration(ElapsedSeconds()).c_str(), FormatDuration(SecondsLeft(done)).c_str());
  std::fflush(stderr);
}

void ProgressLine::Finish() {
  if (enabled_ && drawn_) {
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
  }
  drawn_ = false;
}

}  // namespace thor
