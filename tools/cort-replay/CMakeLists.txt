# cort-replay: publishes recorded detection sequences on cort/detections (and cort/embeddings).
add_executable(cort-replay
  main.cpp
  ../cort-track/sequence_source.cpp
  ../cort-track/progress_bar.cpp
)
target_include_directories(cort-replay PRIVATE ../cort-track)
target_link_libraries(cort-replay PRIVATE cort_dds cort_io cort_config CLI11::CLI11 nlohmann_json::nlohmann_json)
