# cort-detector: images in (a folder, a video file, a camera), detections out on cort/detections.
# cort_detector holds the backends and the frame source (OpenCV, no DDS); the node is a library
# so tests can run it in-process.
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs videoio video dnn objdetect)
add_library(cort_detector STATIC src/motion_detector.cpp src/yolo_detector.cpp src/opencv_object_detector.cpp
                                 src/frame_source.cpp)
target_include_directories(cort_detector PUBLIC include)
target_include_directories(cort_detector SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(cort_detector PUBLIC cort_core cort_io opencv_core opencv_video opencv_videoio opencv_dnn opencv_objdetect
                      PRIVATE opencv_imgproc opencv_imgcodecs)

add_library(cort_detector_node STATIC detector_node.cpp detector_config.cpp)
target_include_directories(cort_detector_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cort_detector_node PUBLIC cort_detector cort_vision_dds cort_dds cort_app)
add_executable(cort-detector main.cpp)
target_link_libraries(cort-detector PRIVATE cort_detector_node)
