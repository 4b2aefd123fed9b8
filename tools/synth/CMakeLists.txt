# cort_synth: the deterministic synthetic scene generator (library) and its CLI, cort-synth.
add_library(cort_synth src/synthetic_scene.cpp)
target_include_directories(cort_synth PUBLIC include)
target_link_libraries(cort_synth PUBLIC cort_core cort_io)
# Byte-identical scenes on every platform need every a*b+c rounded twice: an FMA (which some
# compilers contract to by default on targets that have one) rounds once.
target_compile_options(cort_synth PRIVATE -ffp-contract=off)

# cort_synth_render: the scene drawn as camera frames (OpenCV). Apart from cort_synth, so the
# scene generator, and everything that only needs detections, links no OpenCV.
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
add_library(cort_synth_render src/scene_renderer.cpp)
target_link_libraries(cort_synth_render PUBLIC cort_synth opencv_core PRIVATE opencv_imgproc)
target_include_directories(cort_synth_render SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_compile_options(cort_synth_render PRIVATE -ffp-contract=off)

add_executable(cort-synth cort_synth_main.cpp)
target_link_libraries(cort-synth PRIVATE cort_synth cort_synth_render cort_app opencv_imgcodecs opencv_videoio)
