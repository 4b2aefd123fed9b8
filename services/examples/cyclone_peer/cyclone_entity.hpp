#pragma once
// Entity: one Cyclone DDS entity (participant, topic, reader, writer, waitset), deleted together
// with its children when the Entity goes out of scope, so every exit path tears DDS down.

#include <string>

#include <dds/dds.h>

namespace cort::cyclone_peer {

// `result` when it is not a Cyclone error code; otherwise throws std::runtime_error
// "WHAT: <Cyclone's name of the error>".
dds_return_t check(dds_return_t result, const std::string& what);

class Entity {
 public:
  // `handle` is the result of a dds_create_* call: an error code throws (see check()).
  Entity(dds_entity_t handle, const std::string& what);
  ~Entity();
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;

  dds_entity_t handle() const { return handle_; }

 private:
  dds_entity_t handle_;
};

}  // namespace cort::cyclone_peer
