# cort-tracker: the real-time tracker service (DDS). Its middleware-free parts (StreamJoiner,
# TrackingClock, FailoverLog) are in cort_service, defined in services/CMakeLists.txt so that they
# build and test without DDS. The node is a library so that tests run it in-process
# (node_stop_test).
add_library(cort_tracker_node STATIC tracker_node.cpp dds_group_solver.cpp tracker_summary_report.cpp solver_processes.cpp)
target_include_directories(cort_tracker_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cort_tracker_node PUBLIC cort_dds cort_service cort_app)
add_executable(cort-tracker main.cpp)
target_link_libraries(cort-tracker PRIVATE cort_tracker_node cort_systemd)
