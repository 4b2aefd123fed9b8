# A project of someone else's that tracks with CORT's core: it finds the installed package and
# links cort::core, nothing from CORT's source tree (tests/install/install_test.sh builds it
# against a `cmake --install` prefix).
cmake_minimum_required(VERSION 3.22)
project(cort_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(cort 0.1 REQUIRED)
add_executable(cort_consumer main.cpp)
target_link_libraries(cort_consumer PRIVATE cort::core)
