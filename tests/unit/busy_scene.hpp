#pragma once
// The tracker tests' busy scene: four classes with Car <-> Van flicker, the same for a seed
// everywhere (tracker_test, lazy_reid_test).

#include <cstdint>
#include <string>
#include <vector>

#include "cort/synth/synthetic_scene.hpp"
#include "cort/tracker/class_names.hpp"

namespace cort::test_support {

inline const std::vector<std::string> kBusyClasses = {"Car", "Van", "Pedestrian", "Cyclist"};

inline synth::Scene busyScene(std::uint32_t seed, int frames = 150) {
  synth::SceneSpec spec;
  spec.objects_per_class = {6, 2, 5, 3};
  spec.frames = frames;
  spec.flicker_rate = 0.05;
  spec.flicker_to = {1, 0, -1, -1};  // Car <-> Van
  spec.seed = seed;
  return synth::generateScene(spec, ClassNames(kBusyClasses));
}

}  // namespace cort::test_support
