#pragma once
// A one-line progress bar on stderr, drawn only when stderr is a terminal (logs and CI get the
// per-sequence lines instead of a stream of carriage returns).

#include <cstddef>
#include <string>

namespace cort::app {

class ProgressBar {
 public:
  explicit ProgressBar(std::size_t total, bool enabled = true);
  ~ProgressBar();

  void update(std::size_t done, const std::string& label);
  void clear();  // erase the bar so a normal line can be printed
  bool active() const { return enabled_; }

 private:
  std::size_t total_;
  bool enabled_;
  std::size_t last_width_ = 0;
};

}  // namespace cort::app
