# Deliberately links only the generated types and Fast DDS, not cort_dds: this is what a
# third-party DDS application needs to consume CORT's tracks.
add_executable(cort-track-subscriber main.cpp)
target_link_libraries(cort-track-subscriber PRIVATE cort_idl fastrtps fastcdr)
