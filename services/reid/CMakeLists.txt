# cort-reid: appearance embeddings from images and detections. cort_reid (the embedders) links
# OpenCV and no DDS; the node is a library so tests can run it in-process.
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc dnn)
add_library(cort_reid STATIC src/embedder.cpp src/hsv_stripe_embedder.cpp src/onnx_embedder.cpp src/make_embedder.cpp
                            src/embedding_selection.cpp)
target_include_directories(cort_reid PUBLIC include)
target_include_directories(cort_reid SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(cort_reid PUBLIC cort_core opencv_core opencv_dnn PRIVATE opencv_imgproc)

add_library(cort_reid_node STATIC reid_node.cpp reid_config.cpp)
target_include_directories(cort_reid_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cort_reid_node PUBLIC cort_reid cort_vision_dds cort_dds cort_app)
add_executable(cort-reid main.cpp)
target_link_libraries(cort-reid PRIVATE cort_reid_node)
