# cort-ping: one bare DDS hop (the floor under the tracking pipeline's latency).
add_executable(cort-ping main.cpp)
target_link_libraries(cort-ping PRIVATE cort_dds cort_app CLI11::CLI11 nlohmann_json::nlohmann_json)
