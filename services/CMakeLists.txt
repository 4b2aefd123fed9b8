# The DDS layer: messages generated from idl/cort.idl, the cort_dds library and the examples.
# Everything here is optional: without Fast DDS and fastddsgen the rest of the project (core,
# tools, tests) still builds, so a machine without the middleware can still develop the tracker.
# cort_service: the tracker service's middleware-free logic, testable without DDS.
add_library(cort_service tracker/stream_joiner.cpp tracker/tracking_clock.cpp tracker/failover_log.cpp)
target_include_directories(cort_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cort_service PUBLIC cort_core)

find_package(fastcdr QUIET)
find_package(fastrtps QUIET)
find_program(FASTDDSGEN fastddsgen)
if(NOT fastcdr_FOUND OR NOT fastrtps_FOUND OR NOT FASTDDSGEN)
  message(WARNING "Fast DDS (libfastrtps-dev, libfastcdr-dev) or fastddsgen not found: "
                  "skipping services/ (run tools/install-deps.sh)")
  return()
endif()

# --- cort_idl: the generated message types ---------------------------------------------------
set(CORT_IDL_FILE ${PROJECT_SOURCE_DIR}/idl/cort.idl)
set(CORT_IDL_DIR ${CMAKE_CURRENT_BINARY_DIR}/idl)
set(CORT_IDL_OUTPUTS
  ${CORT_IDL_DIR}/cort.h
  ${CORT_IDL_DIR}/cort.cxx
  ${CORT_IDL_DIR}/cortPubSubTypes.h
  ${CORT_IDL_DIR}/cortPubSubTypes.cxx)
# -replace: without it fastddsgen keeps stale files and still exits 0.
# No -typeobject: peers lacking the same type objects (the discovery server too) crash.
add_custom_command(
  OUTPUT ${CORT_IDL_OUTPUTS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CORT_IDL_DIR}
  COMMAND ${FASTDDSGEN} -replace -d ${CORT_IDL_DIR} ${CORT_IDL_FILE}
  DEPENDS ${CORT_IDL_FILE}
  COMMENT "fastddsgen idl/cort.idl"
  VERBATIM)

add_library(cort_idl STATIC ${CORT_IDL_DIR}/cort.cxx ${CORT_IDL_DIR}/cortPubSubTypes.cxx)
target_include_directories(cort_idl PUBLIC ${CORT_IDL_DIR})
target_link_libraries(cort_idl PUBLIC fastrtps fastcdr)
# Generated code is not ours to fix; keep our -Wall -Wextra -Wpedantic output about our code.
target_compile_options(cort_idl PRIVATE -w)
set_target_properties(cort_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)

# --- cort_shared_image_idl: the bounded, plain image type for data-sharing (idl/cort_shared_image.idl)
# Its own file and library, so the other messages' generated code does not change with it.
set(CORT_SHARED_IMAGE_IDL_FILE ${PROJECT_SOURCE_DIR}/idl/cort_shared_image.idl)
set(CORT_SHARED_IMAGE_IDL_OUTPUTS
  ${CORT_IDL_DIR}/cort_shared_image.h
  ${CORT_IDL_DIR}/cort_shared_image.cxx
  ${CORT_IDL_DIR}/cort_shared_imagePubSubTypes.h
  ${CORT_IDL_DIR}/cort_shared_imagePubSubTypes.cxx)
add_custom_command(
  OUTPUT ${CORT_SHARED_IMAGE_IDL_OUTPUTS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CORT_IDL_DIR}
  COMMAND ${FASTDDSGEN} -replace -d ${CORT_IDL_DIR} ${CORT_SHARED_IMAGE_IDL_FILE}
  DEPENDS ${CORT_SHARED_IMAGE_IDL_FILE}
  COMMENT "fastddsgen idl/cort_shared_image.idl"
  VERBATIM)
add_library(cort_shared_image_idl STATIC ${CORT_IDL_DIR}/cort_shared_image.cxx ${CORT_IDL_DIR}/cort_shared_imagePubSubTypes.cxx)
target_include_directories(cort_shared_image_idl PUBLIC ${CORT_IDL_DIR})
target_link_libraries(cort_shared_image_idl PUBLIC fastrtps fastcdr)
target_compile_options(cort_shared_image_idl PRIVATE -w)

add_subdirectory(dds)
add_subdirectory(examples/track_subscriber)
add_subdirectory(examples/cyclone_peer)

# The tracker service (needs cort_dds).
add_subdirectory(tracker)
add_subdirectory(solver)
# The camera side (needs OpenCV): images over DDS, images in and detections out, embeddings out.
add_subdirectory(vision)
add_subdirectory(detector)
add_subdirectory(reid)
