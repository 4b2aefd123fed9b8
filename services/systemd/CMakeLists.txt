# cort_systemd: readiness and stop notices for Type=notify units (deploy/systemd), through
# Debian's libsystemd (libsystemd-dev). Linked by the service executables only, never by
# common/: the nodes take a callback, so they and their tests know nothing of systemd.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
add_library(cort_systemd STATIC src/service_notifier.cpp)
target_include_directories(cort_systemd PUBLIC include)
target_link_libraries(cort_systemd PRIVATE PkgConfig::LIBSYSTEMD)
