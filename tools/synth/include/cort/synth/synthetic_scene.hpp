#pragma once
// A deterministic synthetic multi-class scene: moving boxes with identities, and the noisy
// detections (misses, occlusions, false positives, class flicker, appearance embeddings) a
// detector would report for them.
//
// Used for the README demo input, for tests that need controlled class flicker, and for
// benchmarks with fixed per-class object counts. The same spec gives byte-identical output on
// every platform with IEEE doubles: no std:: distribution is used (their results are
// implementation-defined), see src/portable_random.hpp.
//
// Each concern draws from its own random stream and every object draws the same number of values
// per frame whatever the rates, so changing one rate changes only what it controls: with the same
// seed, a different miss_rate gives the same trajectories and ground truth and drops detections,
// a different flicker_rate changes only class ids. The re-entry and manoeuvre fields draw from
// streams of their own too, so at 0 (their defaults) a scene is byte-identical to one made before
// they existed, and a different reentry_rate leaves the ground truth and detections of the
// scene's first objects and their replacements as they were (detections up to their order in a
// frame): it only adds the objects that come back.

#include <cstdint>
#include <string>
#include <vector>

#include "cort/tracker/class_names.hpp"
#include "cort/io/sequence.hpp"

namespace cort::synth {

// Bounds that keep a mistyped spec from allocating gigabytes; far above any test or benchmark.
inline constexpr int kMaxFrames = 1'000'000;
inline constexpr int kMaxObjectsPerClass = 10'000;
// (sum of counts + false_positive_rate) times frames: the expected number of detections.
inline constexpr double kMaxObjectFrames = 10'000'000;
inline constexpr int kMaxEmbeddingDim = 4096;
inline constexpr double kMaxEmbeddingValues = 100'000'000;  // object-frames times embedding_dim
inline constexpr double kMaxFalsePositiveRate = 1000.0;
inline constexpr double kMaxTurnRate = 0.5;     // per frame: about 29 degrees
inline constexpr double kMaxAcceleration = 1.0;  // pixels per frame per frame

// What an object of a class looks like: its box sizes (KITTI-like) and, rendered, its outline.
// Car, Van, Truck, Tram: Vehicle; Pedestrian, Person, Person_sitting: Person; Cyclist: Cyclist;
// any other name (case-insensitive): Generic.
enum class ObjectShape { Vehicle, Person, Cyclist, Generic };
ObjectShape shapeOf(const std::string& class_name);

struct SceneSpec {
  // Concurrent objects per class id (index = ClassId); re-entered objects come on top of them.
  std::vector<int> objects_per_class;
  int frames = 200;
  double width = 1242, height = 375;  // image size (KITTI-like)
  double miss_rate = 0.05;            // probability a visible object is not detected in a frame
  // Probability per frame that an object starts an occlusion of 5..25 frames (no detections).
  double occlusion_rate = 0.01;
  // Expected false detections per frame (Poisson), random class, low score. A mean, not a
  // probability, so values above 1 are allowed (up to kMaxFalsePositiveRate).
  double false_positive_rate = 0.2;
  // Probability that a true detection of class c is reported as class flicker_to[c].
  double flicker_rate = 0.0;
  std::vector<int> flicker_to;  // per class id, -1 = none (size = objects_per_class.size() or 0)
  double box_noise = 0.03;      // std of corner noise relative to box size
  int embedding_dim = 16;       // 0 = no embeddings
  double embedding_noise = 0.15;  // std of the gaussian noise added per component
  // Re-entry: probability that an object leaving the image comes back later, the SAME object
  // (id, class, size, identity vector, hence rendered look), from either edge, after an absence
  // of reentry_min_absence..reentry_max_absence frames in which it has no ground truth. Its slot
  // is refilled by a new identity as without re-entry, so a returning object is one more in the
  // image; returning objects (away or back) are at most as many as objects_per_class sums to,
  // and a departure beyond that is not followed by a return. A returned object may leave and
  // return again.
  double reentry_rate = 0.0;
  int reentry_min_absence = 20;
  int reentry_max_absence = 80;
  // Non-linear motion: every object gets its own constant turn, uniform in [-turn_rate,
  // turn_rate] (the sine of the heading change per frame, about radians; the heading turns on
  // the ground plane, so image motion is an ellipse flattened vertically), and its own constant
  // change of cruise speed, uniform in [-acceleration, acceleration] pixels per frame per frame
  // (the speed on the ground plane kept within [0.2, 18] horizontal pixels per frame). 0: straight,
  // constant cruise.
  double turn_rate = 0.0;
  double acceleration = 0.0;
  std::uint32_t seed = 1;
};

struct Scene {
  // first_frame 0, one Frame per frame (empty frames included), detections in a shuffled order.
  // When embedding_dim > 0 every frame's embeddings has one row per detection and embedding_dim
  // columns: the detection's identity vector (a random unit vector) plus N(0, embedding_noise)
  // per component, not normalised. False positives get a fresh random direction each.
  cort::io::DetectionSequence detections;
  // Every object in every frame it is (at least partly) inside the image, box clipped to the
  // image: id >= 1 (one per identity, reused only by the same object re-entering), type = class
  // name, truncated 0/1/2 by the visible fraction (1, >= 1/2, < 1/2), occluded = 2 in frames of
  // an occlusion, else 0, visibility = visible fraction of the unclipped box. Ordered by frame,
  // then class, then slot, then the re-entered objects in the order they came back.
  std::vector<cort::io::TrackedBox> ground_truth;
};

// Throws std::invalid_argument with a message naming the bad field: negative or too large
// counts, objects_per_class.size() != classes.size(), frames outside [1, kMaxFrames], rates
// outside [0, 1] (false_positive_rate: outside [0, kMaxFalsePositiveRate]), non-positive image
// size, negative noise, flicker_to of the wrong size or naming a class out of range, embedding_dim
// outside [0, kMaxEmbeddingDim], a scene beyond kMaxObjectFrames or kMaxEmbeddingValues (with
// re-entry, counting twice the objects), reentry absences outside [1, kMaxFrames] or min > max,
// turn_rate outside [0, kMaxTurnRate], acceleration outside [0, kMaxAcceleration].
// Non-finite values are rejected everywhere.
void validateSceneSpec(const SceneSpec& spec, const cort::ClassNames& classes);

// Validates (see above), then generates. Pure: depends on nothing but its arguments.
Scene generateScene(const SceneSpec& spec, const cort::ClassNames& classes);

}  // namespace cort::synth
