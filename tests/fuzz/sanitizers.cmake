# Included by the top-level CMakeLists.txt when CORT_BUILD_FUZZERS is ON, before any target is
# defined: every library the fuzz targets link (cort_core, cort_io, cort_config, cort_metrics, the
# generated DDS types, cort_dds) is compiled with libFuzzer's coverage instrumentation and with
# AddressSanitizer and UndefinedBehaviorSanitizer, so a finding anywhere in CORT's code stops the
# run. System libraries (yaml-cpp, fastcdr, fastrtps) are not instrumented.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CORT_BUILD_FUZZERS needs clang (libFuzzer): configure with "
                      "-DCMAKE_CXX_COMPILER=clang++ (tools/fuzz.sh does)")
endif()
# -O1 and asserts on (no NDEBUG): Eigen's and the standard library's checks are findings too.
# UBSan errors abort instead of printing and going on, so libFuzzer keeps the input.
add_compile_options(-O1 -gline-tables-only -fno-omit-frame-pointer
                    -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
add_link_options(-fsanitize=address,undefined)
