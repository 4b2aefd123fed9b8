// Linked into every test executable (tests/CMakeLists.txt): the configuration search
// (cort/app/config_search.hpp) must find nothing of the machine's, so that a test and every
// process it starts see only the configurations it names, whatever /etc/cort or the shell's
// $CORT_CONFIG hold. A test of the search sets these itself.
#include <cstdlib>
#include <initializer_list>

namespace {

const bool kHermetic = [] {
  for (const char* variable : {"CORT_CONFIG", "CORT_DETECTOR_CONFIG", "CORT_REID_CONFIG"}) ::unsetenv(variable);
  ::setenv("CORT_CONFIG_DIR", "/nonexistent/cort-test-config-dir", 1);
  return true;
}();

}  // namespace
