# cort-cyclone-peer: a third-party program on Eclipse Cyclone DDS (C API) that talks to CORT's
# Fast DDS processes through nothing but idl/cort.idl, the topic names and compatible QoS
# (docs/dds-interface.md). It does not link Fast DDS or cort_dds; cort_io (plain C++) reads the
# detection file and writes the KITTI rows. Optional: without Cyclone DDS it and its test
# (tests/integration/cyclone_interop_test.cpp) are skipped.
find_package(CycloneDDS QUIET CONFIG)
find_program(CYCLONE_IDLC idlc)
if(NOT CycloneDDS_FOUND OR NOT CYCLONE_IDLC)
  message(STATUS "Eclipse Cyclone DDS (cyclonedds-dev) or its idlc (cyclonedds-tools) not found: "
                 "skipping cort-cyclone-peer and the Cyclone interoperability test (run tools/install-deps.sh)")
  return()
endif()
enable_language(C)

# --- cort_cyclone_idl: idl/cort.idl compiled by Cyclone's idlc into C types --------------------
# -x final: the extensibility Fast DDS 2.9 uses (plain CDR), stated so idlc does not warn that its
# default may change. -t: no XTypes type information in discovery; CORT's fastddsgen types carry
# none either (no -typeobject), so both sides match on the type name alone.
set(CORT_CYCLONE_IDL_DIR ${CMAKE_CURRENT_BINARY_DIR}/idl)
add_custom_command(
  OUTPUT ${CORT_CYCLONE_IDL_DIR}/cort.c ${CORT_CYCLONE_IDL_DIR}/cort.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CORT_CYCLONE_IDL_DIR}
  COMMAND ${CYCLONE_IDLC} -x final -t -o ${CORT_CYCLONE_IDL_DIR} ${PROJECT_SOURCE_DIR}/idl/cort.idl
  DEPENDS ${PROJECT_SOURCE_DIR}/idl/cort.idl
  COMMENT "idlc idl/cort.idl (Cyclone DDS C types)"
  VERBATIM)
# idl/cort_shared_image.idl too: no peer uses it, but it must stay valid IDL for another vendor.
add_custom_command(
  OUTPUT ${CORT_CYCLONE_IDL_DIR}/cort_shared_image.c ${CORT_CYCLONE_IDL_DIR}/cort_shared_image.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CORT_CYCLONE_IDL_DIR}
  COMMAND ${CYCLONE_IDLC} -x final -t -o ${CORT_CYCLONE_IDL_DIR} ${PROJECT_SOURCE_DIR}/idl/cort_shared_image.idl
  DEPENDS ${PROJECT_SOURCE_DIR}/idl/cort_shared_image.idl
  COMMENT "idlc idl/cort_shared_image.idl (Cyclone DDS C types)"
  VERBATIM)
add_library(cort_cyclone_idl STATIC ${CORT_CYCLONE_IDL_DIR}/cort.c ${CORT_CYCLONE_IDL_DIR}/cort_shared_image.c)
target_include_directories(cort_cyclone_idl PUBLIC ${CORT_CYCLONE_IDL_DIR})
target_link_libraries(cort_cyclone_idl PUBLIC CycloneDDS::ddsc)
# Generated code is not ours to fix.
target_compile_options(cort_cyclone_idl PRIVATE -w)

add_executable(cort-cyclone-peer
  main.cpp
  cyclone_entity.cpp
  cort_qos.cpp
  track_subscriber.cpp
  detection_publisher.cpp)
# cort_app for the shared option checks (no middleware in it).
target_link_libraries(cort-cyclone-peer PRIVATE cort_cyclone_idl cort_io cort_app CLI11::CLI11)
target_compile_definitions(cort-cyclone-peer PRIVATE CORT_VERSION="${PROJECT_VERSION}")
