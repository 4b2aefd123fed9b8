# cort-ping: one bare DDS hop (the floor under the tracking pipeline's latency).
add_executable(cort-ping main.cpp ping_hop.cpp ping_publisher.cpp ping_subscriber.cpp)
target_link_libraries(cort-ping PRIVATE cort_dds cort_app)
