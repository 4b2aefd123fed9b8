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

# --- the generated message types: idl/NAME.idl -> library LIBRARY ---------------------------
set(CORT_IDL_DIR ${CMAKE_CURRENT_BINARY_DIR}/idl)
function(cort_generate_idl name library)
  set(idl ${PROJECT_SOURCE_DIR}/idl/${name}.idl)
  set(out ${CORT_IDL_DIR}/${name})
  # -replace: without it fastddsgen keeps stale files and still exits 0.
  # No -typeobject: peers lacking the same type objects (the discovery server too) crash.
  add_custom_command(
    OUTPUT ${out}.h ${out}.cxx ${out}PubSubTypes.h ${out}PubSubTypes.cxx
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CORT_IDL_DIR}
    COMMAND ${FASTDDSGEN} -replace -d ${CORT_IDL_DIR} ${idl}
    DEPENDS ${idl}
    COMMENT "fastddsgen idl/${name}.idl"
    VERBATIM)
  add_library(${library} STATIC ${out}.cxx ${out}PubSubTypes.cxx)
  target_include_directories(${library} PUBLIC ${CORT_IDL_DIR})
  target_link_libraries(${library} PUBLIC fastrtps fastcdr)
  # Generated code is not ours to fix; keep our -Wall -Wextra -Wpedantic output about our code.
  target_compile_options(${library} PRIVATE -w)
  set_target_properties(${library} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# cort_idl: CORT's messages (idl/cort.idl).
cort_generate_idl(cort cort_idl)
# cort_shared_image_idl: the bounded, plain image type for data-sharing, in its own file and
# library, so the other messages' generated code does not change with it.
cort_generate_idl(cort_shared_image cort_shared_image_idl)

add_subdirectory(dds)
add_subdirectory(systemd)
add_subdirectory(examples/track_subscriber)
add_subdirectory(examples/cyclone_peer)

# The tracker service (needs cort_dds).
add_subdirectory(tracker)
add_subdirectory(solver)
# The camera side (needs OpenCV): images over DDS, images in and detections out, embeddings out.
add_subdirectory(vision)
add_subdirectory(detector)
add_subdirectory(reid)
