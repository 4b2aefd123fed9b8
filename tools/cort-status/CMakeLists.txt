# cort-status: the live table of cort/health. The table and its checks are a library of their
# own without DDS (cort_health_table), unit-tested alone; the reader and main need cort_dds.
add_library(cort_health_table STATIC health_table.cpp)
target_include_directories(cort_health_table PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(cort_health_table PUBLIC nlohmann_json::nlohmann_json)
add_executable(cort-status main.cpp health_monitor.cpp)
target_link_libraries(cort-status PRIVATE cort_health_table cort_dds cort_app)
