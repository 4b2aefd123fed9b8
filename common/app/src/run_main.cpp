#include "cort/app/run_main.hpp"

#include <iostream>

#include <CLI/CLI.hpp>

#include "cort/app/output_file.hpp"

namespace cort::app {

void checkOptions(const std::function<void()>& check) {
  try {
    check();
  } catch (const UsageError&) {
    throw;
  } catch (const std::exception& e) {
    throw UsageError(e.what());
  }
}

int runMain(CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" with status 0; CLI11 prints the text and the reason.
    return app.exit(e) == 0 ? 0 : 2;
  }
  const std::string tool = app.get_name();
  try {
    const int status = body();
    // What the body printed may still sit in a buffer: a full stdout is a failed run too.
    flushStandardOutput();
    return status;
  } catch (const UsageError& e) {
    std::cerr << tool << ": error: " << e.what() << "\nRun with --help for more information.\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << tool << ": error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace cort::app
