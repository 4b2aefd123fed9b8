# cort_dds: the participant, typed readers and writers, QoS/topic names and conversions that every
# CORT DDS process shares.
add_library(cort_dds
  src/participant.cpp
  src/qos.cpp
  src/incompatible_qos.cpp
  src/convert.cpp
  src/group_state.cpp
  src/guarded_type.cpp
  src/message_keys.cpp
  src/sample_refusal.cpp
  src/shutdown_signal.cpp
  src/tracker_configuration.cpp
  src/security_profile.cpp
  src/shm_permissions.cpp
  src/stale_shared_memory.cpp
  src/health.cpp
)
target_include_directories(cort_dds PUBLIC include)
# cort_config: the configuration on cort/tracker_config is YAML (tracker_configuration.hpp).
# cort_app: the health publisher's latency histogram (health.hpp).
target_link_libraries(cort_dds PUBLIC cort_idl cort_core cort_config cort_app Threads::Threads)
# OpenSSL: security_profile.cpp checks a profile's files as Fast DDS's security plugins will read
# them, to name a bad one (libfastrtps-dev depends on libssl-dev, so it is there with Fast DDS).
find_package(OpenSSL REQUIRED)
target_link_libraries(cort_dds PRIVATE OpenSSL::Crypto)
