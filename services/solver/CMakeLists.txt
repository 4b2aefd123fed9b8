# cort-solver: one class group's ClassSolver as a DDS process (the remote half of
# cort-tracker --remote-groups). The node is a library so that tests run it in-process
# (node_stop_test).
add_library(cort_solver_node STATIC solver_node.cpp)
target_include_directories(cort_solver_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cort_solver_node PUBLIC cort_dds cort_app)
add_executable(cort-solver main.cpp)
target_link_libraries(cort-solver PRIVATE cort_solver_node cort_systemd)
