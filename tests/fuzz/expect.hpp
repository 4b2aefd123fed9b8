#pragma once
// A property every target checks on what it accepted: false ends the run as a finding (libFuzzer
// keeps the input), like a crash.

#include <cstdio>
#include <cstdlib>

namespace cort::fuzz {

inline void expect(bool condition, const char* what) {
  if (condition) return;
  std::fprintf(stderr, "cort-fuzz: postcondition violated: %s\n", what);
  std::abort();
}

}  // namespace cort::fuzz
