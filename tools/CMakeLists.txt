add_subdirectory(synth)


add_executable(cort-track cort-track/main.cpp cort-track/offline_run.cpp)
target_link_libraries(cort-track PRIVATE cort_app)

if(CORT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(cort-bench
    cort-bench/main.cpp
    cort-bench/assignment_bench.cpp
    cort-bench/assignment_variant.cpp
    cort-bench/bench_scene.cpp
    cort-bench/paper_bench.cpp
    cort-bench/sweep_bench.cpp
    cort-bench/tracker_run.cpp
  )
  target_link_libraries(cort-bench PRIVATE cort_app cort_synth benchmark::benchmark)
  target_compile_definitions(cort-bench PRIVATE CORT_SHARED_DATA="${CORT_SHARED_DATA}")
endif()
add_subdirectory(cort-eval)
add_subdirectory(cort-config)
# cort-tune: a Python 3 script that runs cort-track and cort-eval (tools/cort-tune/cort-tune),
# copied beside them so that it finds them.
configure_file(cort-tune/cort-tune ${CMAKE_CURRENT_BINARY_DIR}/cort-tune/cort-tune COPYONLY)

if(TARGET cort_dds)
  add_subdirectory(cort-replay)
  add_subdirectory(cort-record)
  add_subdirectory(cort-ping)
  add_subdirectory(cort-status)
endif()
if(TARGET cort_detector)
  add_subdirectory(cort-view)
endif()
