# cort_vision_dds: cort/images samples to and from OpenCV images (cort-detector, cort-reid).
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgcodecs)
add_library(cort_vision_dds STATIC src/image_message.cpp)
target_include_directories(cort_vision_dds PUBLIC include)
target_include_directories(cort_vision_dds SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(cort_vision_dds PUBLIC cort_dds opencv_core PRIVATE opencv_imgcodecs)
