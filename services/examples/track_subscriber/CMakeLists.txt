# Deliberately links only the generated types and Fast DDS, not cort_dds: this is what a
# third-party DDS application needs to consume CORT's tracks.
add_executable(cort-track-subscriber main.cpp)
target_link_libraries(cort-track-subscriber PRIVATE cort_idl fastrtps fastcdr)
# The version string every CORT binary reports (see the top-level CMakeLists.txt), as a macro:
# no CORT library for one string.
target_compile_definitions(cort-track-subscriber PRIVATE CORT_VERSION="${CORT_VERSION_STRING}")
