# Run by `cmake --install` (cmake/install.cmake): installs what names install paths, for the
# prefix given at install time (CMAKE_INSTALL_PREFIX then), so `--prefix P` gives units and an
# environment file that point into P.
#   SYSCONFDIR/cort/*.yaml, detector/, reid/, schemas   the presets (deploy/config)
#   SYSCONFDIR/cort/cort.env                            deploy/systemd/cort.env.in; an existing
#                                                       one is kept (it is the site's)
#   P/lib/systemd/system/*.service                      deploy/systemd/*.service.in
# SYSCONFDIR is /etc for the prefix /usr and P/etc otherwise, as GNUInstallDirs has it.
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(sysconfdir "/etc")
elseif(IS_ABSOLUTE "${CORT_SYSCONFDIR_RELATIVE}")
  set(sysconfdir "${CORT_SYSCONFDIR_RELATIVE}")
else()
  set(sysconfdir "${CMAKE_INSTALL_PREFIX}/${CORT_SYSCONFDIR_RELATIVE}")
endif()
# The names the .in files use.
set(CORT_INSTALL_BINDIR "${CMAKE_INSTALL_PREFIX}/${CORT_BINDIR}")
set(CORT_INSTALL_CONFIG_DIR "${sysconfdir}/cort")
set(CORT_INSTALL_DATA_DIR "${CMAKE_INSTALL_PREFIX}/${CORT_DATADIR}/cort")
set(CORT_INSTALL_DOC_DIR "${CMAKE_INSTALL_PREFIX}/${CORT_DOCDIR}")

# file(INSTALL) puts $DESTDIR in front of its destinations itself; a test of what is there must.
set(config_dest "${CORT_INSTALL_CONFIG_DIR}")
file(GLOB presets "${CORT_SOURCE_DIR}/deploy/config/*.yaml" "${CORT_SOURCE_DIR}/deploy/config/*.schema.json")
file(INSTALL ${presets} DESTINATION "${config_dest}")
file(INSTALL "${CORT_SOURCE_DIR}/deploy/config/detector" "${CORT_SOURCE_DIR}/deploy/config/reid"
     DESTINATION "${config_dest}")

# A staging folder per destination: installs to two prefixes at once (the tests) do not share it.
string(MD5 destination_hash "$ENV{DESTDIR}${CMAKE_INSTALL_PREFIX}")
set(CORT_STAGING_DIR "${CORT_STAGING_DIR}/${destination_hash}")
file(MAKE_DIRECTORY "${CORT_STAGING_DIR}")
configure_file("${CORT_SOURCE_DIR}/deploy/systemd/cort.env.in" "${CORT_STAGING_DIR}/cort.env" @ONLY)
if(EXISTS "$ENV{DESTDIR}${config_dest}/cort.env")
  message(STATUS "Kept: $ENV{DESTDIR}${config_dest}/cort.env (the site's; the shipped one is ${CORT_INSTALL_DATA_DIR}/systemd/cort.env)")
else()
  file(INSTALL "${CORT_STAGING_DIR}/cort.env" DESTINATION "${config_dest}")
endif()
file(INSTALL "${CORT_STAGING_DIR}/cort.env" DESTINATION "${CORT_INSTALL_DATA_DIR}/systemd")

file(GLOB units "${CORT_SOURCE_DIR}/deploy/systemd/*.service.in")
set(staged_units "")
foreach(unit ${units})
  get_filename_component(name "${unit}" NAME)
  string(REGEX REPLACE "\\.in$" "" name "${name}")
  configure_file("${unit}" "${CORT_STAGING_DIR}/${name}" @ONLY)
  list(APPEND staged_units "${CORT_STAGING_DIR}/${name}")
endforeach()
file(INSTALL ${staged_units} DESTINATION "${CMAKE_INSTALL_PREFIX}/${CORT_SYSTEMD_UNIT_DIR}")
