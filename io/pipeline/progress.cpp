#include "io/pipeline/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace sloshfem {

ProgressStyle progress_style(bool quiet) {
  if (quiet) return ProgressStyle::quiet;
  return ::isatty(STDERR_FILENO) ? ProgressStyle::bar : ProgressStyle::lines;
}

std::string progress_bar_text(double fraction, const std::string& stage, double seconds, int width) {
  const double f = std::clamp(std::isfinite(fraction) ? fraction : 0.0, 0.0, 1.0);
  const int filled = int(std::floor(f * width + 1e-9));
  char tail[48];
  std::snprintf(tail, sizeof tail, "] %3d%%  ", int(std::floor(100 * f + 1e-9)));
  char clock[32];
  std::snprintf(clock, sizeof clock, "  %.1f s", seconds);
  return "[" + std::string(filled, '#') + std::string(width - filled, '.') + tail + stage + clock;
}

ProgressDisplay::ProgressDisplay(ProgressStyle style, std::FILE* stream) : style_(style), stream_(stream) {
  if (style_ == ProgressStyle::bar) ticker_ = std::thread([this] { tick(); });
}

ProgressDisplay::~ProgressDisplay() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (style_ == ProgressStyle::bar && drawn_ && !finished_) std::fputc('\n', stream_);
    finished_ = true;
  }
  wake_.notify_all();
  if (ticker_.joinable()) ticker_.join();
}

void ProgressDisplay::update(const std::string& stage, double fraction) {
  if (style_ == ProgressStyle::quiet) return;
  const std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  fraction_ = std::max(fraction_, std::clamp(fraction, 0.0, 1.0));
  if (style_ == ProgressStyle::lines) {
    // One line per stage: repeated reports of the same stage add nothing to a log.
    if (stage != stage_) {
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
      std::fprintf(stream_, "[%7.2f s] %s\n", t, stage.c_str());
      std::fflush(stream_);
    }
    stage_ = stage;
    return;
  }
  stage_ = stage;
  draw_locked();
}

ProgressFunction ProgressDisplay::span(double begin, double end) {
  if (style_ == ProgressStyle::quiet) return {};
  return [this, begin, end](const std::string& stage, double fraction) {
    update(stage, begin + std::clamp(fraction, 0.0, 1.0) * (end - begin));
  };
}

void ProgressDisplay::finish() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (finished_ || style_ == ProgressStyle::quiet) return;
  if (style_ == ProgressStyle::bar) {
    fraction_ = 1.0;
    stage_ = "done";
    draw_locked();
    std::fputc('\n', stream_);
    std::fflush(stream_);
  }
  finished_ = true;
  wake_.notify_all();
}

void ProgressDisplay::draw_locked() {
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::string line = progress_bar_text(fraction_, stage_, t);
  const std::size_t width = line.size();
  // "\r" returns to the start of the line; spaces blank what a longer previous bar left behind.
  if (width < drawn_width_) line.append(drawn_width_ - width, ' ');
  std::fprintf(stream_, "\r%s", line.c_str());
  std::fflush(stream_);
  drawn_width_ = width;
  drawn_ = true;
}

void ProgressDisplay::tick() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!finished_) {
    wake_.wait_for(lock, std::chrono::milliseconds(250));
    if (!finished_ && drawn_) draw_locked();
  }
}

}  // namespace sloshfem
