# cort-solver: one class group's ClassSolver as a DDS process (the remote half of
# cort-tracker --remote-groups).
add_executable(cort-solver main.cpp solver_node.cpp)
target_link_libraries(cort-solver PRIVATE cort_dds cort_app)
