// cort/group/<group>/state as cort-tracker receives it (and GroupFrame.resume as cort-solver
// does): a GroupState deserialized as Fast DDS does, validated, converted, and restored into a
// ClassSolver of the synthetic preset's group of that name (the first group for another name),
// which then steps one empty frame. A valid state never allocates past its bounds; restore may
// refuse it (std::invalid_argument), never crash.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "cort/config/tracker_config_yaml.hpp"
#include "cort/dds/group_state.hpp"
#include "cort/tracker/class_groups.hpp"
#include "cort/tracker/class_names.hpp"
#include "cort/tracker/class_solver.hpp"
#include "dds_receive.hpp"
#include "expect.hpp"

namespace {
struct Groups {
  cort::TrackerConfig config;
  std::vector<cort::ClassGroup> groups;
  Groups() : config(cort::config::loadConfigOrPreset("synthetic").tracker) {
    const cort::ClassNames classes(config.classes);
    groups = cort::makeClassGroups(config, classes).groups();
  }
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Groups kGroups;
  cort::msg::GroupState message;
  if (!cort::fuzz::receive(data, size, message)) return 0;
  try {
    cort::dds::validate(message);
    const cort::GroupSnapshot snapshot = cort::dds::toGroupSnapshot(message);
    cort::fuzz::expect(snapshot.tracks.size() == message.tracks().size(), "one track per track");
    const cort::ClassGroup* group = &kGroups.groups.front();
    for (const cort::ClassGroup& g : kGroups.groups)
      if (g.name == message.group()) group = &g;
    cort::ClassSolver solver(*group, cort::groupConfig(kGroups.config, *group));
    solver.restore(snapshot);
    cort::fuzz::expect(solver.trackCount() == snapshot.tracks.size(), "a restored solver holds the state's tracks");
    cort::Frame next;
    next.number = snapshot.stepped ? snapshot.last_frame + 1 : 0;
    (void)solver.step(next, {});
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
