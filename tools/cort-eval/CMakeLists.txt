# cort-eval: TrackEval-compatible HOTA / CLEAR / Identity evaluation of tracker result files.
add_executable(cort-eval main.cpp)
target_link_libraries(cort-eval PRIVATE cort_metrics cort_io cort_app)
