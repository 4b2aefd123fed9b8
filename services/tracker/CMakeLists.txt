# cort-tracker: the real-time tracker service (DDS). Its middleware-free parts (StreamJoiner, FailoverLog) are
# in cort_service, defined in services/CMakeLists.txt so that they build and test without DDS.
add_executable(cort-tracker
  main.cpp
  tracker_summary_report.cpp
  tracker_node.cpp
  dds_group_solver.cpp
)
target_include_directories(cort-tracker PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cort-tracker PRIVATE cort_dds cort_service cort_app)
