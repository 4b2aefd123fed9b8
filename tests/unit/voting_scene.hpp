#pragma once
// The scene the snapshot, state and failover-recovery tests share: four classes in one group
// (so every track carries a class vote), Car <-> Van flicker (the votes matter) and embeddings
// (appearance histories), stepped with every detection of each frame.

#include <cstdint>
#include <string>
#include <vector>

#include "cort/synth/synthetic_scene.hpp"
#include "cort/tracker/class_groups.hpp"
#include "cort/tracker/class_names.hpp"
#include "cort/tracker/detection.hpp"

namespace cort::testing {

inline const std::vector<std::string> kVotingClasses = {"Car", "Van", "Pedestrian", "Cyclist"};

// Every class in one group.
inline const ClassGroup kVotingGroup{"all", {0, 1, 2, 3}};

// `frames` frames of objects_per_class objects, 5 % of Car and Van detections called the other.
inline synth::Scene votingScene(int frames, std::uint32_t seed = 7, std::vector<int> objects_per_class = {6, 2, 5, 3},
                                int embedding_dim = 8) {
  synth::SceneSpec spec;
  spec.objects_per_class = std::move(objects_per_class);
  spec.frames = frames;
  spec.flicker_rate = 0.05;
  spec.flicker_to = {1, 0, -1, -1};
  spec.embedding_dim = embedding_dim;
  spec.seed = seed;
  return synth::generateScene(spec, ClassNames(kVotingClasses));
}

// The indices of every detection of `f`.
inline std::vector<int> everyDetection(const Frame& f) {
  std::vector<int> all(f.detections.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  return all;
}

}  // namespace cort::testing
