// Progress of a command on stderr (issue 7, point 4): a redrawn single-line bar when stderr is a
// terminal, one timestamped line per stage when it is not (logs stay readable), nothing with --quiet.
#pragma once
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

namespace sloshfem {

// Called when a computation enters a stage: its name and the fraction (0..1) of the callee's own
// work done so far. Empty: no progress wanted.
using ProgressFunction = std::function<void(const std::string& stage, double fraction)>;

enum class ProgressStyle { quiet, lines, bar };

// quiet when `quiet`, bar when stderr is a terminal, lines otherwise.
ProgressStyle progress_style(bool quiet);

// One bar line, e.g. "[##########..........]  50%  meshing  12.3 s" (`width` '#'/'.' cells).
std::string progress_bar_text(double fraction, const std::string& stage, double seconds, int width = 20);

// Thread-safe display of one run's progress on `stream`. In bar style a ticker thread redraws the
// line every 0.25 s so the elapsed time moves during long stages.
class ProgressDisplay {
 public:
  explicit ProgressDisplay(ProgressStyle style, std::FILE* stream = stderr);
  ~ProgressDisplay();  // ends an unfinished bar's line, so an error message starts on its own line
  ProgressDisplay(const ProgressDisplay&) = delete;
  ProgressDisplay& operator=(const ProgressDisplay&) = delete;

  // Enters `stage` with `fraction` of the run done (never moves the bar backwards).
  void update(const std::string& stage, double fraction);
  // A ProgressFunction for a part of the run that covers [begin, end] of it.
  ProgressFunction span(double begin, double end);
  // Draws 100 % and ends the bar's line; later updates are ignored.
  void finish();
  bool active() const { return style_ != ProgressStyle::quiet; }

 private:
  void draw_locked();
  void tick();

  const ProgressStyle style_;
  std::FILE* const stream_;
  const std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::mutex mutex_;
  std::condition_variable wake_;
  std::string stage_;
  double fraction_ = 0.0;
  std::size_t drawn_width_ = 0;  // characters of the last bar, blanked by a shorter redraw
  bool drawn_ = false, finished_ = false;
  std::thread ticker_;
};

}  // namespace sloshfem
