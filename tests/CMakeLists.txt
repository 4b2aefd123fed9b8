find_package(GTest REQUIRED)
include(GoogleTest)

# Data the data-driven tests read; they skip with a message when it is absent.
set(CORT_TEST_ENV "CORT_SHARED_DATA=${CORT_SHARED_DATA}")
# Every test, and every process a test starts, runs on the loopback-only DDS profile: no DDS
# traffic, multicast discovery included, leaves the machine's loopback (deploy/dds/README.md).
# A second property rather than a second ENVIRONMENT entry: gtest_discover_tests (CMake 3.25)
# splits a list-valued property into separate arguments, and all but the first are lost.
set(CORT_DDS_TEST_PROFILE "${PROJECT_SOURCE_DIR}/deploy/dds/loopback.xml")
set(CORT_TEST_ENV_MODIFICATION "FASTRTPS_DEFAULT_PROFILES_FILE=set:${CORT_DDS_TEST_PROFILE}")

function(cort_add_test name)
  # support/hermetic_config_search.cpp: no configuration of the machine's reaches a test.
  add_executable(${name} ${ARGN} ${CMAKE_CURRENT_SOURCE_DIR}/support/hermetic_config_search.cpp)
  target_link_libraries(${name} PRIVATE cort_app cort_synth GTest::gtest_main nlohmann_json::nlohmann_json)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    CORT_TRACK_BIN="$<TARGET_FILE:cort-track>"
    CORT_SYNTH_BIN="$<TARGET_FILE:cort-synth>"
    CORT_EVAL_BIN="$<TARGET_FILE:cort-eval>"
    CORT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CORT_DDS_TEST_PROFILE="${CORT_DDS_TEST_PROFILE}")
  gtest_discover_tests(${name} PROPERTIES ENVIRONMENT "${CORT_TEST_ENV}"
                       ENVIRONMENT_MODIFICATION "${CORT_TEST_ENV_MODIFICATION}" DISCOVERY_TIMEOUT 60)
endfunction()

cort_add_test(geometry_test unit/geometry_test.cpp)
cort_add_test(kalman_filter_test unit/kalman_filter_test.cpp)
cort_add_test(assignment_test unit/assignment_test.cpp)
cort_add_test(sparse_assignment_test unit/sparse_assignment_test.cpp)
cort_add_test(track_lifecycle_test unit/track_lifecycle_test.cpp)
cort_add_test(embedding_history_test unit/embedding_history_test.cpp)
cort_add_test(class_groups_test unit/class_groups_test.cpp)
cort_add_test(class_solver_test unit/class_solver_test.cpp)
cort_add_test(tracker_test unit/tracker_test.cpp)
cort_add_test(lazy_reid_test unit/lazy_reid_test.cpp)
cort_add_test(frame_validation_test unit/frame_validation_test.cpp)
cort_add_test(offline_track_buffer_test unit/offline_track_buffer_test.cpp)
cort_add_test(fixed_lag_refiner_test unit/fixed_lag_refiner_test.cpp)
cort_add_test(worker_pool_test unit/worker_pool_test.cpp)
cort_add_test(failover_solver_test unit/failover_solver_test.cpp)
cort_add_test(failover_recovery_test unit/failover_recovery_test.cpp)
cort_add_test(tracker_pipeline_test unit/tracker_pipeline_test.cpp)
cort_add_test(shared_executor_test unit/shared_executor_test.cpp)
cort_add_test(frame_gap_test unit/frame_gap_test.cpp)
cort_add_test(class_solver_snapshot_test unit/class_solver_snapshot_test.cpp)
cort_add_test(latency_histogram_test unit/latency_histogram_test.cpp)
cort_add_test(reported_track_count_test unit/reported_track_count_test.cpp)
cort_add_test(effective_config_test unit/effective_config_test.cpp)
# The configuration search order: -c, $CORT_CONFIG, the configuration directory, the default.
cort_add_test(config_search_test unit/config_search_test.cpp)
target_compile_definitions(config_search_test PRIVATE CORT_CONFIG_BIN="$<TARGET_FILE:cort-config>")
add_dependencies(config_search_test cort-track cort-config)
cort_add_test(result_writer_test unit/result_writer_test.cpp)
cort_add_test(stream_limits_test unit/stream_limits_test.cpp)
cort_add_test(run_main_test unit/run_main_test.cpp)
cort_add_test(option_checks_test unit/option_checks_test.cpp)
cort_add_test(config_test unit/config_test.cpp)
cort_add_test(config_keys_test unit/config_keys_test.cpp)
cort_add_test(group_overrides_test unit/group_overrides_test.cpp)
cort_add_test(config_docs_test unit/config_docs_test.cpp)
target_link_libraries(config_docs_test PRIVATE yaml-cpp)
cort_add_test(io_test unit/io_mot_test.cpp unit/io_kitti_test.cpp unit/io_roundtrip_test.cpp unit/io_shared_data_test.cpp)
cort_add_test(io_stream_test unit/io_stream_test.cpp)
cort_add_test(synthetic_scene_test unit/synthetic_scene_test.cpp)
# The scene drawn as frames (OpenCV), and cort-synth --render's sequence and video.
cort_add_test(scene_renderer_test unit/scene_renderer_test.cpp)
target_link_libraries(scene_renderer_test PRIVATE cort_synth_render opencv_imgproc opencv_imgcodecs opencv_videoio)
add_dependencies(scene_renderer_test cort-synth)
# Scenes whose objects come back (same id and look) and curve or change speed.
cort_add_test(scene_reentry_test unit/scene_reentry_test.cpp)
target_link_libraries(scene_reentry_test PRIVATE cort_synth_render)
add_dependencies(scene_reentry_test cort-synth)
cort_add_test(fuzz_findings_test unit/fuzz_findings_test.cpp)
# Class groups against per-class splitting on a scene whose classes flicker (cort-synth, cort-track, cort-eval).
cort_add_test(golden_test integration/golden_test.cpp)
cort_add_test(cort_track_cli_test integration/cort_track_cli_test.cpp)
add_dependencies(cort_track_cli_test cort-track cort-synth)
add_dependencies(golden_test cort-track)
cort_add_test(metrics_test unit/metrics_test.cpp unit/metrics_dataset_test.cpp)
cort_add_test(metrics_reference_test integration/metrics_reference_test.cpp)
target_link_libraries(metrics_test PRIVATE cort_metrics)
target_link_libraries(metrics_reference_test PRIVATE cort_metrics)
cort_add_test(stream_joiner_test unit/stream_joiner_test.cpp)
target_link_libraries(stream_joiner_test PRIVATE cort_service)
cort_add_test(stream_runs_unit_test unit/stream_runs_unit_test.cpp)
target_link_libraries(stream_runs_unit_test PRIVATE cort_service)
cort_add_test(cort_config_cli_test integration/cort_config_cli_test.cpp)
target_compile_definitions(cort_config_cli_test PRIVATE CORT_CONFIG_BIN="$<TARGET_FILE:cort-config>")
add_dependencies(cort_config_cli_test cort-config)
cort_add_test(failover_log_test unit/failover_log_test.cpp)
target_link_libraries(failover_log_test PRIVATE cort_service)
cort_add_test(accuracy_test integration/accuracy_test.cpp)
add_dependencies(accuracy_test cort-track cort-eval)

# Every binary's --version, --help and exit statuses (CORT_DOMAIN_ID 150, though none of its runs
# creates a participant).
cort_add_test(cli_conventions_test integration/cli_conventions_test.cpp)
target_compile_definitions(cli_conventions_test PRIVATE CORT_VERSION="${CORT_VERSION_STRING}")
add_dependencies(cli_conventions_test cort-track cort-eval cort-synth)
if(TARGET cort-bench)
  target_compile_definitions(cli_conventions_test PRIVATE CORT_BENCH_BIN="$<TARGET_FILE:cort-bench>")
  add_dependencies(cli_conventions_test cort-bench)
endif()
if(TARGET cort-tracker)
  target_compile_definitions(cli_conventions_test PRIVATE
    CORT_REPLAY_BIN="$<TARGET_FILE:cort-replay>"
    CORT_RECORD_BIN="$<TARGET_FILE:cort-record>"
    CORT_TRACKER_BIN="$<TARGET_FILE:cort-tracker>"
    CORT_SOLVER_BIN="$<TARGET_FILE:cort-solver>"
    CORT_SUBSCRIBER_BIN="$<TARGET_FILE:cort-track-subscriber>"
    CORT_PING_BIN="$<TARGET_FILE:cort-ping>"
    CORT_DETECTOR_BIN="$<TARGET_FILE:cort-detector>"
    CORT_REID_BIN="$<TARGET_FILE:cort-reid>"
    CORT_STATUS_BIN="$<TARGET_FILE:cort-status>")
  add_dependencies(cli_conventions_test cort-replay cort-record cort-tracker cort-solver cort-track-subscriber cort-ping
                   cort-detector cort-reid cort-status)
endif()

# Strict numeric options in every binary, and writers on a full device (CORT_DOMAIN_ID 223: only
# its cort-ping run creates a participant).
cort_add_test(strict_options_test integration/strict_options_test.cpp)
target_compile_definitions(strict_options_test PRIVATE CORT_CONFIG_BIN="$<TARGET_FILE:cort-config>")
add_dependencies(strict_options_test cort-track cort-eval cort-synth cort-config)
if(TARGET cort-tracker)
  target_compile_definitions(strict_options_test PRIVATE
    CORT_REPLAY_BIN="$<TARGET_FILE:cort-replay>"
    CORT_RECORD_BIN="$<TARGET_FILE:cort-record>"
    CORT_TRACKER_BIN="$<TARGET_FILE:cort-tracker>"
    CORT_SOLVER_BIN="$<TARGET_FILE:cort-solver>"
    CORT_SUBSCRIBER_BIN="$<TARGET_FILE:cort-track-subscriber>"
    CORT_PING_BIN="$<TARGET_FILE:cort-ping>"
    CORT_STATUS_BIN="$<TARGET_FILE:cort-status>")
  add_dependencies(strict_options_test cort-replay cort-record cort-tracker cort-solver cort-track-subscriber cort-ping
                   cort-status)
endif()

# The DDS layer is optional (services/ skips itself without Fast DDS). Each DDS test uses its own
# domain id, set in the test itself (dds_smoke_test: 101, 102; cli_conventions_test: 150; the
# ones below).
if(TARGET cort_dds)
  cort_add_test(dds_smoke_test integration/dds_smoke_test.cpp)
  target_link_libraries(dds_smoke_test PRIVATE cort_dds)
  # The cort/tracker_config message and its checks, without DDS traffic.
  cort_add_test(tracker_configuration_test unit/tracker_configuration_test.cpp)
  target_link_libraries(tracker_configuration_test PRIVATE cort_dds)
  # cort/group/<group>/state: the snapshot on the wire and its checks, without DDS traffic.
  cort_add_test(group_state_test unit/group_state_test.cpp)
  target_link_libraries(group_state_test PRIVATE cort_dds)
  # cort_unbounded_idl: idl/cort.idl without its string bounds, in module cort_unbounded
  # (support/unbounded_idl.cmake): what a hostile or broken peer can put on the wire.
  set(CORT_UNBOUNDED_DIR ${CMAKE_CURRENT_BINARY_DIR}/unbounded_idl)
  add_custom_command(
    OUTPUT ${CORT_UNBOUNDED_DIR}/cort_unbounded.cxx ${CORT_UNBOUNDED_DIR}/cort_unboundedPubSubTypes.cxx
           ${CORT_UNBOUNDED_DIR}/cort_unbounded.h ${CORT_UNBOUNDED_DIR}/cort_unboundedPubSubTypes.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CORT_UNBOUNDED_DIR}
    COMMAND ${CMAKE_COMMAND} -DIN=${PROJECT_SOURCE_DIR}/idl/cort.idl -DOUT=${CORT_UNBOUNDED_DIR}/cort_unbounded.idl
            -P ${CMAKE_CURRENT_SOURCE_DIR}/support/unbounded_idl.cmake
    COMMAND ${FASTDDSGEN} -replace -d ${CORT_UNBOUNDED_DIR} ${CORT_UNBOUNDED_DIR}/cort_unbounded.idl
    DEPENDS ${PROJECT_SOURCE_DIR}/idl/cort.idl ${CMAKE_CURRENT_SOURCE_DIR}/support/unbounded_idl.cmake
    COMMENT "fastddsgen cort_unbounded.idl (tests)"
    VERBATIM)
  add_library(cort_unbounded_idl STATIC ${CORT_UNBOUNDED_DIR}/cort_unbounded.cxx
                                        ${CORT_UNBOUNDED_DIR}/cort_unboundedPubSubTypes.cxx)
  target_include_directories(cort_unbounded_idl PUBLIC ${CORT_UNBOUNDED_DIR})
  target_link_libraries(cort_unbounded_idl PUBLIC fastrtps fastcdr)
  target_compile_options(cort_unbounded_idl PRIVATE -w)
  # GuardedType, refusal reports, key and name bounds, without DDS traffic.
  cort_add_test(dds_bounds_test unit/dds_bounds_test.cpp)
  target_link_libraries(dds_bounds_test PRIVATE cort_dds cort_unbounded_idl)
  # cort-detector's motion backend and frame source on rendered frames; and the camera pipeline
  # on pixels, cort-synth --render -> cort-detector -> cort-tracker -> cort-record -> cort-eval
  # (domain 226).
  cort_add_test(motion_detector_test unit/motion_detector_test.cpp)
  target_link_libraries(motion_detector_test PRIVATE cort_detector cort_synth_render opencv_imgcodecs opencv_videoio)
  # The onnx backend on models the test generates (python3-onnx), hog and cascade (domain 227).
  cort_add_test(yolo_detector_test unit/yolo_detector_test.cpp)
  target_link_libraries(yolo_detector_test PRIVATE cort_detector opencv_imgcodecs)
  target_compile_definitions(yolo_detector_test PRIVATE CORT_DETECTOR_BIN="$<TARGET_FILE:cort-detector>")
  add_dependencies(yolo_detector_test cort-detector)
  # The bounded SharedImage to and from cv::Mat (data-sharing images, services/vision).
  cort_add_test(shared_image_test unit/shared_image_test.cpp)
  target_link_libraries(shared_image_test PRIVATE cort_vision_dds)
  cort_add_test(reid_test unit/reid_test.cpp)
  target_link_libraries(reid_test PRIVATE cort_reid cort_vision_dds cort_synth_render)
  # The onnx re-ID backend on models the test generates (python3-onnx); per-class limits.
  cort_add_test(onnx_embedder_test unit/onnx_embedder_test.cpp)
  target_link_libraries(onnx_embedder_test PRIVATE cort_reid)
  # cort-detector's and cort-reid's YAML configurations, and their samples in deploy/config.
  cort_add_test(service_config_test unit/service_config_test.cpp)
  target_link_libraries(service_config_test PRIVATE cort_detector_node cort_reid_node)
  cort_add_test(cort_view_test integration/cort_view_test.cpp)
  target_link_libraries(cort_view_test PRIVATE cort_detector opencv_imgcodecs opencv_videoio)
  target_compile_definitions(cort_view_test PRIVATE CORT_VIEW_BIN="$<TARGET_FILE:cort-view>")
  add_dependencies(cort_view_test cort-view cort-synth)
  # Bad input to the camera pipeline over DDS: a source dying mid-stream (cort-detector ->
  # Class groups against per-class splitting under class flicker, offline (cort-track) and over
  # DDS processes (cort-replay -> cort-tracker -> cort-record, domains 78 and 79).
  cort_add_test(class_groups_flicker_test integration/class_groups_flicker_test.cpp)
  target_link_libraries(class_groups_flicker_test PRIVATE cort_dds)
  target_compile_definitions(class_groups_flicker_test PRIVATE
    CORT_REPLAY_BIN="$<TARGET_FILE:cort-replay>"
    CORT_RECORD_BIN="$<TARGET_FILE:cort-record>"
    CORT_TRACKER_BIN="$<TARGET_FILE:cort-tracker>")
  add_dependencies(class_groups_flicker_test cort-track cort-synth cort-eval cort-replay cort-record cort-tracker)
  # cort-reid's limits.max_per_class over DDS (domain 64).
  cort_add_test(reid_limits_test integration/reid_limits_test.cpp)
  target_link_libraries(reid_limits_test PRIVATE cort_vision_dds opencv_core)
  target_compile_definitions(reid_limits_test PRIVATE CORT_REID_BIN="$<TARGET_FILE:cort-reid>")
  add_dependencies(reid_limits_test cort-reid)
  # cort-tracker, domain 75) and images whose size disagrees with their header (cort-reid, 76).
  cort_add_test(camera_bad_input_test integration/camera_bad_input_test.cpp)
  target_link_libraries(camera_bad_input_test PRIVATE cort_vision_dds opencv_core)
  target_compile_definitions(camera_bad_input_test PRIVATE
    CORT_DETECTOR_BIN="$<TARGET_FILE:cort-detector>"
    CORT_REID_BIN="$<TARGET_FILE:cort-reid>"
    CORT_TRACKER_BIN="$<TARGET_FILE:cort-tracker>")
  add_dependencies(camera_bad_input_test cort-detector cort-reid cort-tracker cort-synth)
  # cort-view --live over DDS equals the offline cort-view on the recorded file; bad images
  # (domains 70-73).
  cort_add_test(cort_view_live_test integration/cort_view_live_test.cpp)
  target_link_libraries(cort_view_live_test PRIVATE cort_vision_dds opencv_imgcodecs opencv_videoio)
  target_compile_definitions(cort_view_live_test PRIVATE
    CORT_VIEW_BIN="$<TARGET_FILE:cort-view>"
    CORT_DETECTOR_BIN="$<TARGET_FILE:cort-detector>"
    CORT_REPLAY_BIN="$<TARGET_FILE:cort-replay>"
    CORT_RECORD_BIN="$<TARGET_FILE:cort-record>"
    CORT_TRACKER_BIN="$<TARGET_FILE:cort-tracker>")
  add_dependencies(cort_view_live_test cort-view cort-detector cort-replay cort-record cort-tracker cort-synth)
  cort_add_test(detector_pipeline_test integration/detector_pipeline_test.cpp)
  target_link_libraries(detector_pipeline_test PRIVATE cort_dds)
  target_compile_definitions(detector_pipeline_test PRIVATE
    CORT_DETECTOR_BIN="$<TARGET_FILE:cort-detector>"
    CORT_REID_BIN="$<TARGET_FILE:cort-reid>"
    CORT_RECORD_BIN="$<TARGET_FILE:cort-record>"
    CORT_TRACKER_BIN="$<TARGET_FILE:cort-tracker>")
  add_dependencies(detector_pipeline_test cort-detector cort-reid cort-record cort-tracker cort-synth cort-eval)
  # cort-detector and cort-reid configured by YAML, cort-reid's onnx backend on a generated model
  # (domains 80-81).
  cort_add_test(reid_onnx_pipeline_test integration/reid_onnx_pipeline_test.cpp)
  target_link_libraries(reid_onnx_pipeline_test PRIVATE cort_dds)
  target_compile_definitions(reid_onnx_pipeline_test PRIVATE
    CORT_DETECTOR_BIN="$<TARGET_FILE:cort-detector>"
    CORT_REID_BIN="$<TARGET_FILE:cort-reid>")
  add_dependencies(reid_onnx_pipeline_test cort-detector cort-reid cort-synth)
  # Over-long keys from a peer writing the unbounded types: cort-tracker and cort-record refuse
  # and count them and the good stream beside them equals cort-track; and one peer doing every
  # hostile thing of issue 9 at once (domains 210-212).
  cort_add_test(hostile_publisher_test integration/hostile_publisher_test.cpp)
  target_link_libraries(hostile_publisher_test PRIVATE cort_dds cort_unbounded_idl)
  target_compile_definitions(hostile_publisher_test PRIVATE
    CORT_REPLAY_BIN="$<TARGET_FILE:cort-replay>"
    CORT_RECORD_BIN="$<TARGET_FILE:cort-record>"
    CORT_TRACKER_BIN="$<TARGET_FILE:cort-tracker>")
  add_dependencies(hostile_publisher_test cort-replay cort-record cort-tracker cort-track cort-synth)
  # The DDS processes as child processes (integration/dds_pipeline.hpp): cort-replay and
  # cort-record against this test process (domains 111-113), the example subscriber (118) and
  # cort-ping (125) in replay_record_test; the whole replay -> tracker -> record pipeline (114,
  # 115, 120, 126, 127) in pipeline_test; with remote cort-solvers (116, 117, 119) in
  # remote_solver_test; cort-tracker --spawn-solvers, its solvers restarted, stopped, and nothing
  # left after a stopped or killed tracker (40, 41, 43, 44) in spawned_solvers_test.
  # The configuration carried by the pipeline (cort/tracker_config): recorder, solvers and class
  # tables in pipeline_config_test (domains 180-185, 188, 200) and class_table_test (186, 187).
  # Across hosts: tracker, solvers and replay/recorder in three network namespaces
  # (tools/netns-hosts.sh, root only, else skipped), on deploy/dds/multihost-udp.xml, with multicast
  # discovery, a discovery server and DDS Security (multihost_test, domains 20-25).
  foreach(test replay_record_test pipeline_test remote_solver_test spawned_solvers_test pipeline_config_test
               class_table_test multihost_test)
    cort_add_test(${test} integration/${test}.cpp)
    target_link_libraries(${test} PRIVATE cort_dds)
    target_compile_definitions(${test} PRIVATE
      CORT_REPLAY_BIN="$<TARGET_FILE:cort-replay>"
      CORT_RECORD_BIN="$<TARGET_FILE:cort-record>"
      CORT_TRACKER_BIN="$<TARGET_FILE:cort-tracker>"
      CORT_SOLVER_BIN="$<TARGET_FILE:cort-solver>"
      CORT_SUBSCRIBER_BIN="$<TARGET_FILE:cort-track-subscriber>"
      CORT_PING_BIN="$<TARGET_FILE:cort-ping>")
    add_dependencies(${test} cort-ping cort-track-subscriber cort-replay cort-record cort-tracker cort-solver cort-track cort-synth)
  endforeach()
  # cort/health and cort-status: the table's checks and bounds alone (health_table_test), and a
  # replay -> tracker (+ remote solver) -> record pipeline and the camera side (detector -> re-ID ->
  # tracker) watched by cort-status, and a hostile cort/health peer (domains 50-53).
  cort_add_test(health_table_test unit/health_table_test.cpp)
  target_link_libraries(health_table_test PRIVATE cort_health_table)
  cort_add_test(health_test integration/health_test.cpp)
  target_link_libraries(health_test PRIVATE cort_dds)
  target_compile_definitions(health_test PRIVATE
    CORT_REPLAY_BIN="$<TARGET_FILE:cort-replay>"
    CORT_RECORD_BIN="$<TARGET_FILE:cort-record>"
    CORT_TRACKER_BIN="$<TARGET_FILE:cort-tracker>"
    CORT_SOLVER_BIN="$<TARGET_FILE:cort-solver>"
    CORT_STATUS_BIN="$<TARGET_FILE:cort-status>"
    CORT_DETECTOR_BIN="$<TARGET_FILE:cort-detector>"
    CORT_REID_BIN="$<TARGET_FILE:cort-reid>")
  add_dependencies(health_test cort-replay cort-record cort-tracker cort-solver cort-status cort-detector cort-reid
                   cort-track cort-synth)
  # cort-tracker (and cort-solvers) as child processes against this test process (domains 121-123,
  # 140, 141, 225).
  cort_add_test(tracker_service_test integration/tracker_service_test.cpp)
  target_link_libraries(tracker_service_test PRIVATE cort_dds)
  target_compile_definitions(tracker_service_test PRIVATE CORT_TRACKER_BIN="$<TARGET_FILE:cort-tracker>"
                                                          CORT_SOLVER_BIN="$<TARGET_FILE:cort-solver>")
  add_dependencies(tracker_service_test cort-tracker cort-solver)
  # Time and runs: stamps with a frame rate count missing frames (stream_time_test, domains 190,
  # 191); restarts and end of stream in cort-tracker and its remote solvers (stream_runs_test,
  # 192-194) and in cort-record, with cort-replay's end of stream (record_runs_test, 195-197).
  # Writer teardown while a matched reader never acknowledges (a stopped cort-solver, domain 199).
  # Streams that expire (stream_lifecycle_test, domains 215-217, 222), stream churn (218), frame
  # order (frame_order_test, 219), cort-record's flushing and files per tracker
  # (record_lifecycle_test, 220, 221).
  # Every long-running node's stop() ends its run(), in-process (domains 189, 201-204).
  cort_add_test(node_stop_test integration/node_stop_test.cpp)
  target_link_libraries(node_stop_test PRIVATE cort_tracker_node cort_solver_node cort_record_node cort_replay_node)
  foreach(test stream_time_test stream_runs_test record_runs_test writer_teardown_test stream_churn_test
               stream_lifecycle_test frame_order_test record_lifecycle_test)
    cort_add_test(${test} integration/${test}.cpp)
    target_link_libraries(${test} PRIVATE cort_dds)
    target_compile_definitions(${test} PRIVATE
      CORT_REPLAY_BIN="$<TARGET_FILE:cort-replay>"
      CORT_RECORD_BIN="$<TARGET_FILE:cort-record>"
      CORT_TRACKER_BIN="$<TARGET_FILE:cort-tracker>"
      CORT_SOLVER_BIN="$<TARGET_FILE:cort-solver>")
    add_dependencies(${test} cort-replay cort-record cort-tracker cort-solver cort-track cort-synth)
  endforeach()
  # cort-record on frame numbers and stamps across the whole int64 range (domain 224).
  cort_add_test(record_frame_numbers_test integration/record_frame_numbers_test.cpp)
  target_link_libraries(record_frame_numbers_test PRIVATE cort_dds)
  target_compile_definitions(record_frame_numbers_test PRIVATE CORT_RECORD_BIN="$<TARGET_FILE:cort-record>")
  add_dependencies(record_frame_numbers_test cort-record)
  # Another vendor's DDS: cort-cyclone-peer (Eclipse Cyclone DDS) against cort-replay, cort-tracker
  # and cort-record (domains 170-173).
  if(TARGET cort-cyclone-peer)
    cort_add_test(cyclone_interop_test integration/cyclone_interop_test.cpp)
    target_compile_definitions(cyclone_interop_test PRIVATE
      CORT_REPLAY_BIN="$<TARGET_FILE:cort-replay>"
      CORT_RECORD_BIN="$<TARGET_FILE:cort-record>"
      CORT_TRACKER_BIN="$<TARGET_FILE:cort-tracker>"
      CORT_CYCLONE_PEER_BIN="$<TARGET_FILE:cort-cyclone-peer>"
      CORT_VERSION="${PROJECT_VERSION}")
    add_dependencies(cyclone_interop_test cort-cyclone-peer cort-replay cort-record cort-tracker cort-track)
  else()
    message(STATUS "cyclone_interop_test not built: Eclipse Cyclone DDS not found (see services/examples/cyclone_peer)")
  endif()
  # Fast DDS XML profiles reach participants and endpoints, and the loopback profile keeps the
  # traffic on 127.0.0.1 (cort-ping and this test process, domains 130-133); raw 1280x720 images
  # cross each deploy profile's shared memory alone (65-67).
  cort_add_test(dds_profile_test integration/dds_profile_test.cpp)
  target_link_libraries(dds_profile_test PRIVATE cort_dds)
  target_compile_definitions(dds_profile_test PRIVATE CORT_PING_BIN="$<TARGET_FILE:cort-ping>")
  add_dependencies(dds_profile_test cort-ping)
  # DDS Security (deploy/security/): the secured pipeline against a plain participant, another CA's
  # and identities without a grant; /dev/shm modes; bad profiles; secured cort-ping (domains
  # 205-208). The profiles are made by deploy/security/make-security.sh (openssl) in a scratch dir.
  cort_add_test(security_test integration/security_test.cpp)
  target_link_libraries(security_test PRIVATE cort_dds)
  target_compile_definitions(security_test PRIVATE
    CORT_REPLAY_BIN="$<TARGET_FILE:cort-replay>"
    CORT_RECORD_BIN="$<TARGET_FILE:cort-record>"
    CORT_TRACKER_BIN="$<TARGET_FILE:cort-tracker>"
    CORT_SOLVER_BIN="$<TARGET_FILE:cort-solver>"
    CORT_SUBSCRIBER_BIN="$<TARGET_FILE:cort-track-subscriber>"
    CORT_PING_BIN="$<TARGET_FILE:cort-ping>")
  add_dependencies(security_test cort-replay cort-record cort-tracker cort-solver cort-track-subscriber cort-ping cort-track cort-synth)
  # Type=notify readiness: cort-tracker's and cort-solver's READY=1 and STOPPING=1 on a
  # NOTIFY_SOCKET the test opens (domains 30-32 and 34).
  cort_add_test(systemd_notify_test integration/systemd_notify_test.cpp)
  target_compile_definitions(systemd_notify_test PRIVATE
    CORT_TRACKER_BIN="$<TARGET_FILE:cort-tracker>"
    CORT_SOLVER_BIN="$<TARGET_FILE:cort-solver>")
  add_dependencies(systemd_notify_test cort-tracker cort-solver)
  # Incompatible QoS reported once per endpoint with the policy's name (this test process and
  # cort-tracker, domains 135 and 136).
  cort_add_test(dds_incompatible_qos_test integration/dds_incompatible_qos_test.cpp)
  target_link_libraries(dds_incompatible_qos_test PRIVATE cort_dds)
  target_compile_definitions(dds_incompatible_qos_test PRIVATE CORT_TRACKER_BIN="$<TARGET_FILE:cort-tracker>")
  add_dependencies(dds_incompatible_qos_test cort-tracker)
endif()
# The benchmark chain on a few tiny benchmarks: cort-bench's JSON -> tools/plot-bench.py -> PNGs
# and tables.md (files checked, no time); skipped without python3-matplotlib.
if(TARGET cort-bench)
  add_test(NAME cort_bench_plot_smoke
           COMMAND ${PROJECT_SOURCE_DIR}/tools/cort-bench/plot_smoke_test.sh $<TARGET_FILE:cort-bench>
                   ${PROJECT_SOURCE_DIR}/tools/plot-bench.py ${CMAKE_CURRENT_BINARY_DIR}/cort_bench_plot_smoke)
  set_tests_properties(cort_bench_plot_smoke PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

# cort-tune (tools/cort-tune): a small grid and random search on the KITTI dev data, checked
# against cort-track and cort-eval run by hand (tests/tools/cort_tune_test.sh; skipped, with a
# message, without the data).
add_test(NAME cort_tune
         COMMAND ${PROJECT_SOURCE_DIR}/tests/tools/cort_tune_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cort_tune)
set_tests_properties(cort_tune PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 ENVIRONMENT "${CORT_TEST_ENV}")

# cmake --install into a scratch prefix (tests/install/install_test.sh): the FHS layout and the
# installed binaries on the installed presets; a consumer project built against the prefix alone
# (find_package(cort), cort::core); systemd-analyze verify on the installed units (skipped, with
# a message, without systemd-analyze); the installed units under a real systemd, PID 1 of a
# private namespace (skipped, with a message, where it cannot run; DDS domain 33). They install
# what the build made, so they need the whole build (as ctest runs after tools/build.sh).
foreach(mode layout consumer units systemd)
  add_test(NAME install_${mode}
           COMMAND ${PROJECT_SOURCE_DIR}/tests/install/install_test.sh ${mode} ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/install_${mode})
  set_tests_properties(install_${mode} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
                       ENVIRONMENT "CORT_CONSUMER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}")
endforeach()
