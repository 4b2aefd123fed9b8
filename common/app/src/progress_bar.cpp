#include "cort/app/progress_bar.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace cort::app {

ProgressBar::ProgressBar(std::size_t total, bool enabled)
    : total_(std::max<std::size_t>(total, 1)), enabled_(enabled && isatty(fileno(stderr)) == 1) {}

ProgressBar::~ProgressBar() { clear(); }

void ProgressBar::update(std::size_t done, const std::string& label) {
  if (!enabled_) return;
  constexpr int kWidth = 30;
  const double fraction = std::min(1.0, static_cast<double>(done) / static_cast<double>(total_));
  const int filled = static_cast<int>(fraction * kWidth);
  std::string line = "\r[" + std::string(static_cast<std::size_t>(filled), '#') +
                     std::string(static_cast<std::size_t>(kWidth - filled), '.') + "] ";
  char pct[16];
  std::snprintf(pct, sizeof pct, "%3d%% ", static_cast<int>(fraction * 100.0));
  line += pct + label;
  const std::size_t width = line.size();
  if (width < last_width_) line += std::string(last_width_ - width, ' ');
  last_width_ = width;
  std::fputs(line.c_str(), stderr);
  std::fflush(stderr);
}

void ProgressBar::clear() {
  if (!enabled_ || last_width_ == 0) return;
  std::fprintf(stderr, "\r%s\r", std::string(last_width_, ' ').c_str());
  std::fflush(stderr);
  last_width_ = 0;
}

}  // namespace cort::app
