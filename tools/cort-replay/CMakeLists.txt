# cort-replay: publishes recorded detection sequences on cort/detections (and cort/embeddings).
# The node is a library so that tests run it in-process (node_stop_test).
add_library(cort_replay_node STATIC replay_node.cpp)
target_include_directories(cort_replay_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cort_replay_node PUBLIC cort_dds cort_app)
add_executable(cort-replay main.cpp)
target_link_libraries(cort-replay PRIVATE cort_replay_node)
