# cort-ping: one bare DDS hop (the floor under the tracking pipeline's latency), with detections,
# images as cort/images carries them, or the bounded SharedImage with data-sharing.
add_executable(cort-ping main.cpp ping_hop.cpp ping_publisher.cpp ping_subscriber.cpp ping_stamps.cpp ping_payload.cpp
                         ping_image.cpp ping_shared_image.cpp)
target_link_libraries(cort-ping PRIVATE cort_dds cort_app cort_vision_dds cort_shared_image_idl)
