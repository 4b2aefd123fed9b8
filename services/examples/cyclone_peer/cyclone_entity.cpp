#include "cyclone_entity.hpp"

#include <stdexcept>

namespace cort::cyclone_peer {

dds_return_t check(dds_return_t result, const std::string& what) {
  if (result < 0) throw std::runtime_error(what + ": " + dds_strretcode(result));
  return result;
}

Entity::Entity(dds_entity_t handle, const std::string& what) : handle_(check(handle, what)) {}

Entity::~Entity() { dds_delete(handle_); }

}  // namespace cort::cyclone_peer
