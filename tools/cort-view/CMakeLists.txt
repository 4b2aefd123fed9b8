# cort-view: tracks drawn over their video (OpenCV). It reads frames as cort-detector does.
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
add_executable(cort-view main.cpp track_overlay.cpp)
target_link_libraries(cort-view PRIVATE cort_app cort_detector opencv_imgproc opencv_imgcodecs opencv_videoio)
