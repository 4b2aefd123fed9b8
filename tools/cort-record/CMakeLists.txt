# cort-record: writes the tracks published on cort/tracks to MOT or KITTI result files.
add_executable(cort-record main.cpp record_node.cpp)
target_link_libraries(cort-record PRIVATE cort_dds cort_app)
