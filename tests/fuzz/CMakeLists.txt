# libFuzzer targets, one per file parser, the YAML loader, and the validation of each incoming
# DDS message type (tests/fuzz/README.md). Built only with -DCORT_BUILD_FUZZERS=ON and clang, in
# a build folder of their own (tools/fuzz.sh); `cort_fuzzers` builds them all.

add_custom_target(cort_fuzzers)

function(cort_add_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(cort_fuzzers ${name})
endfunction()

# File parsers (cort_io) and the files cort-eval reads (cort_metrics).
cort_add_fuzzer(kitti_detections_fuzz cort_io cort_config)
cort_add_fuzzer(kitti_tracks_fuzz cort_io)
cort_add_fuzzer(mot_detections_fuzz cort_io)
cort_add_fuzzer(mot_tracks_fuzz cort_io)
cort_add_fuzzer(seqinfo_fuzz cort_io)
cort_add_fuzzer(pointrcnn_fuzz cort_io cort_config)
cort_add_fuzzer(embeddings_fuzz cort_io cort_config)
cort_add_fuzzer(kitti_seqmap_fuzz cort_metrics)
cort_add_fuzzer(mot_seqmap_fuzz cort_metrics)
cort_add_fuzzer(kitti_eval_fuzz cort_metrics)
cort_add_fuzzer(mot_eval_fuzz cort_metrics)

# The YAML configuration loader (cort_config).
cort_add_fuzzer(config_fuzz cort_config)

# Incoming DDS messages (cort_dds's validation and conversion on the generated types).
if(TARGET cort_dds)
  foreach(type detection_frame embedding_frame embedding_request track_frame tracker_configuration group_frame
               group_tracks group_state solver_status)
    cort_add_fuzzer(msg_${type}_fuzz cort_dds)
  endforeach()
  # Not a fuzzer: writes the message targets' seed corpora (tools/fuzz.sh runs it).
  add_executable(make_message_seeds make_message_seeds.cpp)
  target_link_libraries(make_message_seeds PRIVATE cort_dds cort_io cort_config)
  add_dependencies(cort_fuzzers make_message_seeds)
else()
  message(WARNING "Fast DDS not found: the message fuzz targets are not built")
endif()
