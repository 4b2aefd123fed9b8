#pragma once
// The exit-status convention of every CORT binary, in one place:
//   0  success; also --help and --version
//   1  bad input, a bad configuration or a runtime failure (a DDS entity that cannot be made, an
//      unwritable file, a standard output that cannot be written): any std::exception, printed
//      on stderr as "<tool>: error: <what>"
//   2  bad command-line options: what CLI11 rejects while parsing, and UsageError for what can
//      only be checked afterwards (a value out of range, options that conflict)
// A tool's body may return another status of its own: cort-replay returns 130 (the shell's
// 128 + SIGINT) when SIGINT or SIGTERM interrupted it and it shut down cleanly.

#include <functional>
#include <stdexcept>

namespace CLI {
class App;
}

namespace cort::app {

// A command-line option that is wrong, found after parsing: exit status 2.
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Runs `check`, rethrowing any std::exception it throws as a UsageError: for option values that
// a lower layer checks (e.g. a domain id also taken from the environment).
void checkOptions(const std::function<void()>& check);

// Parses `argv` into `app`, then runs `body`; returns the exit status above (body's on success).
int runMain(CLI::App& app, int argc, char** argv, const std::function<int()>& body);

}  // namespace cort::app
