# cort_core: the tracker itself. Eigen and the C++ standard library only, no middleware.
add_library(cort_core
  core/src/geometry/box_check.cpp
  core/src/geometry/box_similarity.cpp
  core/src/assignment/cost_matrix.cpp
  core/src/assignment/assignment_algorithm.cpp
  core/src/assignment/jonker_volgenant.cpp
  core/src/assignment/hungarian.cpp
  core/src/assignment/overlap_index.cpp
  core/src/assignment/sparse_assignment.cpp
  core/src/track/track_state.cpp
  core/src/track/kalman_filter.cpp
  core/src/track/embedding_history.cpp
  core/src/track/track_lifecycle.cpp
  core/src/tracker/class_names.cpp
  core/src/tracker/class_groups.cpp
  core/src/tracker/config_value.cpp
  core/src/tracker/config_keys.cpp
  core/src/tracker/tracker_config.cpp
  core/src/tracker/frame_limits.cpp
  core/src/tracker/class_solver.cpp
  core/src/tracker/class_solver_snapshot.cpp
  core/src/tracker/worker_pool.cpp
  core/src/tracker/failover_solver.cpp
  core/src/tracker/tracker.cpp
  core/src/tracker/lazy_reid.cpp
  core/src/offline/offline_track_buffer.cpp
  core/src/offline/fixed_lag_refiner.cpp
)
target_include_directories(cort_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/core/include>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# cort::core, as find_package(cort) gives it to other projects (cmake/install.cmake).
set_target_properties(cort_core PROPERTIES EXPORT_NAME core)
add_library(cort::core ALIAS cort_core)
target_link_libraries(cort_core PUBLIC Eigen3::Eigen Threads::Threads)

# cort_io: file formats. Standard library only, on top of the core's types.
add_library(cort_io
  io/src/parse_error.cpp
  io/src/mot.cpp
  io/src/kitti.cpp
  io/src/pointrcnn.cpp
  io/src/embeddings.cpp
  io/src/frame_stream.cpp
)
target_include_directories(cort_io PUBLIC io/include)
target_link_libraries(cort_io PUBLIC cort_core)

# cort_config: the YAML configuration, kept out of the core so the core stays framework-free.
add_library(cort_config
  config/src/yaml_document.cpp
  config/src/option_table.cpp
  config/src/option_reference.cpp
  config/src/detector_option_table.cpp
  config/src/reid_option_table.cpp
  config/src/tracker_config_yaml.cpp
  config/src/tracker_config_writer.cpp
  config/src/config_reference.cpp
  config/src/config_schema.cpp
  config/src/config_source.cpp
)
target_include_directories(cort_config PUBLIC config/include)
target_link_libraries(cort_config PUBLIC cort_core PRIVATE yaml-cpp nlohmann_json::nlohmann_json)

# The deploy/config presets are compiled in, so `--config kitti` works from any folder and the
# binaries never depend on where the source tree is.
file(GLOB CORT_PRESET_FILES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/deploy/config/*.yaml")
# Re-run CMake when a preset changes, so the compiled-in text never goes stale.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CORT_PRESET_FILES})
set(CORT_PRESET_ENTRIES "")
foreach(preset_file ${CORT_PRESET_FILES})
  get_filename_component(preset_name "${preset_file}" NAME_WE)
  file(READ "${preset_file}" preset_text)
  string(APPEND CORT_PRESET_ENTRIES "    {\"${preset_name}\", R\"cortpreset(${preset_text})cortpreset\"},\n")
endforeach()
configure_file(config/src/presets.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/presets.cpp" @ONLY)
target_sources(cort_config PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/presets.cpp")
add_subdirectory(metrics)

# cort_app: what every command-line tool and process shares, above the core and below the
# middleware (no DDS here): the common options, the effective configuration, input discovery,
# the result writer, --stats JSON, the exit-status convention, the version, the progress bar,
# latency and track counters, the runs of streams that come and go.
configure_file(app/src/version.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/version.cpp" @ONLY)
add_library(cort_app
  app/src/common_options.cpp
  app/src/option_checks.cpp
  app/src/output_file.cpp
  app/src/effective_config.cpp
  app/src/input_options.cpp
  app/src/sequence_source.cpp
  app/src/sequence_stream.cpp
  app/src/result_writer.cpp
  app/src/stats_file.cpp
  app/src/run_main.cpp
  app/src/progress_bar.cpp
  app/src/latency_histogram.cpp
  app/src/reported_track_count.cpp
  app/src/stream_runs.cpp
  app/src/rate_limited_log.cpp
  app/src/stream_limits.cpp
  app/src/option_config.cpp
  app/src/config_search.cpp
  "${CMAKE_CURRENT_BINARY_DIR}/version.cpp"
)
target_include_directories(cort_app PUBLIC app/include)
# The last step of the configuration search (config_search.hpp): the installed sysconfdir's cort/.
set_property(SOURCE app/src/config_search.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             CORT_INSTALL_CONFIG_DIR="${CMAKE_INSTALL_FULL_SYSCONFDIR}/cort")
target_link_libraries(cort_app PUBLIC cort_core cort_io cort_config CLI11::CLI11 nlohmann_json::nlohmann_json)
