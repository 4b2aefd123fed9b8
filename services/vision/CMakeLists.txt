# cort_vision_dds: cort/images samples to and from OpenCV images (cort-detector, cort-reid), and the
# bounded SharedImage for same-host data-sharing (cort-ping --payload shared-image).
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgcodecs)
add_library(cort_vision_dds STATIC src/image_message.cpp src/shared_image.cpp)
target_include_directories(cort_vision_dds PUBLIC include)
target_include_directories(cort_vision_dds SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(cort_vision_dds PUBLIC cort_dds cort_shared_image_idl opencv_core PRIVATE opencv_imgcodecs)
