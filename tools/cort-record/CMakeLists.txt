# cort-record: writes the tracks published on cort/tracks to MOT or KITTI result files.
# The node is a library so that tests run it in-process (node_stop_test).
add_library(cort_record_node STATIC record_node.cpp)
target_include_directories(cort_record_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cort_record_node PUBLIC cort_dds cort_app)
add_executable(cort-record main.cpp)
target_link_libraries(cort-record PRIVATE cort_record_node)
