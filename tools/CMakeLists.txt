add_subdirectory(synth)


add_executable(cort-track cort-track/main.cpp)
target_link_libraries(cort-track PRIVATE cort_app CLI11::CLI11 nlohmann_json::nlohmann_json)

if(CORT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(cort-bench
    cort-bench/assignment_bench.cpp
    cort-bench/tracker_bench.cpp
  )
  target_link_libraries(cort-bench PRIVATE cort_core cort_io cort_synth benchmark::benchmark nlohmann_json::nlohmann_json)
  target_compile_definitions(cort-bench PRIVATE CORT_SHARED_DATA="${CORT_SHARED_DATA}")
endif()
add_subdirectory(cort-eval)
add_subdirectory(cort-config)

if(TARGET cort_dds)
  add_subdirectory(cort-replay)
  add_subdirectory(cort-record)
  add_subdirectory(cort-ping)
endif()
