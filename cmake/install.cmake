# `cmake --install BUILD [--prefix P]`: the FHS layout of an installed CORT (docs/operating.md,
# "Installing"):
#   P/bin/cort-*                         the binaries
#   SYSCONFDIR/cort/                     the configuration presets (deploy/config), the detector/
#                                        and reid/ samples, their schemas, and cort.env, the
#                                        environment file of the systemd units
#                                        (SYSCONFDIR: /etc for P=/usr, else P/etc)
#   P/share/cort/dds/                    the Fast DDS profiles (deploy/dds)
#   P/share/cort/security/               make-security.sh and its README (deploy/security)
#   P/share/cort/samples/synthetic/      the demo input
#   P/lib/systemd/system/                the units (deploy/systemd; systemd reads /usr/lib and
#                                        /usr/local/lib/systemd/system)
#   P/include/cort/, P/LIBDIR/libcort_core.a, P/LIBDIR/cmake/cort/ (LIBDIR: GNUInstallDirs)
#                                        cort_core for find_package(cort) -> cort::core
# The units and cort.env name the binaries, the configuration and the profiles by path, so they
# are written at install time for the prefix given then (cmake/install_units.cmake).
include(CMakePackageConfigHelpers)

set(CORT_SYSTEMD_UNIT_DIR "lib/systemd/system" CACHE STRING
    "Where the systemd units go, relative to the install prefix")
set(CORT_CMAKE_PACKAGE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/cort")

# --- the binaries: those this build made -----------------------------------------------------
set(cort_installed_programs "")
foreach(program cort-track cort-eval cort-config cort-synth cort-tracker cort-solver cort-detector cort-reid
                cort-record cort-replay cort-ping cort-status cort-view cort-track-subscriber cort-cyclone-peer)
  if(TARGET ${program})
    list(APPEND cort_installed_programs ${program})
  endif()
endforeach()
install(TARGETS ${cort_installed_programs} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/cort-tune/cort-tune DESTINATION ${CMAKE_INSTALL_BINDIR})

# --- cort::core: the Eigen-only library and its headers ---------------------------------------
install(TARGETS cort_core EXPORT cortTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/common/core/include/cort DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT cortTargets NAMESPACE cort:: DESTINATION ${CORT_CMAKE_PACKAGE_DIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/cortConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/cortConfig.cmake
                              INSTALL_DESTINATION ${CORT_CMAKE_PACKAGE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/cortConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cortConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/cortConfigVersion.cmake
        DESTINATION ${CORT_CMAKE_PACKAGE_DIR})

# --- configuration, profiles, security, samples -----------------------------------------------
# The sysconfdir is resolved at install time as GNUInstallDirs does (/etc for the prefix /usr),
# so that `--prefix` given to cmake --install is honoured; see install_units.cmake.
install(CODE "
  set(CORT_SOURCE_DIR \"${PROJECT_SOURCE_DIR}\")
  set(CORT_BINDIR \"${CMAKE_INSTALL_BINDIR}\")
  set(CORT_DATADIR \"${CMAKE_INSTALL_DATADIR}\")
  set(CORT_DOCDIR \"${CMAKE_INSTALL_DOCDIR}\")
  set(CORT_SYSCONFDIR_RELATIVE \"${CMAKE_INSTALL_SYSCONFDIR}\")
  set(CORT_SYSTEMD_UNIT_DIR \"${CORT_SYSTEMD_UNIT_DIR}\")
  set(CORT_STAGING_DIR \"${CMAKE_CURRENT_BINARY_DIR}/installed-units\")
  include(\"${CMAKE_CURRENT_LIST_DIR}/install_units.cmake\")
")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/deploy/dds/ DESTINATION ${CMAKE_INSTALL_DATADIR}/cort/dds)
install(FILES ${PROJECT_SOURCE_DIR}/deploy/security/README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/cort/security)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/deploy/security/make-security.sh DESTINATION ${CMAKE_INSTALL_DATADIR}/cort/security)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/deploy/samples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/cort/samples)
install(FILES ${PROJECT_SOURCE_DIR}/docs/operating.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
