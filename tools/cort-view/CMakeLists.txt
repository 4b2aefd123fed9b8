# cort-view: tracks drawn over their video (OpenCV), from a result file or live from cort/tracks.
# It reads frames as cort-detector does; live, it subscribes as cort-record does (cort_dds) and
# takes cort/images as cort-reid does (cort_vision_dds).
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
add_executable(cort-view main.cpp track_overlay.cpp view_output.cpp live_view.cpp)
target_link_libraries(cort-view PRIVATE cort_app cort_detector cort_dds cort_vision_dds opencv_imgproc opencv_imgcodecs
                                        opencv_videoio)
