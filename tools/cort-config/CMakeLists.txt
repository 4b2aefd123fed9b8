# cort-config: the key reference, the JSON schema and a configuration check, from the key table.
add_executable(cort-config main.cpp)
target_link_libraries(cort-config PRIVATE cort_config cort_app CLI11::CLI11)
target_compile_definitions(cort-config PRIVATE CORT_VERSION="${PROJECT_VERSION}")
