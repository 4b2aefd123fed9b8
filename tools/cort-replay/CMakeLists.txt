# cort-replay: publishes recorded detection sequences on cort/detections (and cort/embeddings).
add_executable(cort-replay main.cpp replay_node.cpp)
target_link_libraries(cort-replay PRIVATE cort_dds cort_app)
