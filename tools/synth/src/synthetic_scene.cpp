#include "cort/synth/synthetic_scene.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cort/geometry/box.hpp"
#include "cort/tracker/detection.hpp"
#include "portable_random.hpp"

namespace cort::synth {

namespace {

using detail::PortableRandom;

// One random stream per concern (see the header): the stream id is mixed into the seed.
enum Stream : std::uint32_t {
  kMotionStream = 1,         // creation of objects and their motion
  kIdentityStream = 2,       // identity vectors
  kOcclusionStream = 3,      // occlusion starts and lengths
  kDetectionStream = 4,      // misses, box noise, scores, class flicker
  kEmbeddingNoiseStream = 5, // noise on true detections' embeddings
  kFalsePositiveStream = 6,  // everything about false positives
  kShuffleStream = 7,        // detection order within a frame
  // Re-entered objects draw everything from streams of their own, so that re-entry never moves
  // a draw of the other objects.
  kReturnMotionStream = 8,      // their edge, speed and manoeuvre on coming back, and motion
  kReturnOcclusionStream = 9,
  kReturnDetectionStream = 10,
  kReturnEmbeddingNoiseStream = 11,
  kReentryStream = 12,          // at every departure: whether and after how long it comes back
  kManoeuvreStream = 13,        // turn and speed change of the scene's (non-returned) objects
};

// Motion model constants, in pixels and frames.
constexpr double kMinSpeed = 1.0;  // cruise |vx|: "a few px/frame"
constexpr double kMaxSpeed = 6.0;
constexpr double kMaxVerticalSpeed = 0.3;
constexpr double kCruisePull = 0.05;        // velocity relaxes back towards its cruise value...
constexpr double kAccelerationStd = 0.1;    // ...against a small random acceleration
constexpr double kVerticalAccelerationStd = 0.03;
constexpr double kMaxGrowth = 0.003;        // relative size change per frame
constexpr double kGrowthJitterStd = 0.001;
constexpr double kMinScale = 0.5;           // size drift stays within [1/2, 2] of the initial size
constexpr double kMaxScale = 2.0;
constexpr double kAspectJitter = 0.1;
constexpr double kHorizonFraction = 0.4;    // the image row far objects stand on, from the top
// A turning heading turns on the ground plane: its vertical image component is this much smaller.
constexpr double kGroundVerticalScale = 0.25;
constexpr double kMinCruiseSpeed = 0.2;     // an accelerating object's cruise speed (on the ground
constexpr double kMaxCruiseSpeed = 18.0;    // plane, in horizontal pixels per frame) stays within
constexpr int kMinOcclusionFrames = 5;
constexpr int kMaxOcclusionFrames = 25;
constexpr double kTrueScoreMin = 0.5;
constexpr double kTrueScoreMax = 1.0;
constexpr double kFalseScoreMin = 0.05;
constexpr double kFalseScoreMax = 0.45;

// Pixel extents of a class's boxes, smallest (far) to largest (near).
struct SizeRange {
  double min_width, max_width, min_height, max_height;
};

std::string toLower(const std::string& text) {
  std::string lower = text;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lower;
}

// KITTI-like sizes for the shapes we know, a generic square-ish range otherwise.
SizeRange sizeRangeFor(const std::string& class_name) {
  switch (shapeOf(class_name)) {
    case ObjectShape::Vehicle: return {80.0, 200.0, 50.0, 120.0};
    case ObjectShape::Person: return {25.0, 60.0, 60.0, 150.0};
    case ObjectShape::Cyclist: return {40.0, 80.0, 60.0, 130.0};
    case ObjectShape::Generic: break;
  }
  return {40.0, 120.0, 40.0, 120.0};
}

// The true state of one object. The box is unclipped: entering and leaving objects extend past
// the image border, and only what is inside is reported.
struct SceneObject {
  std::int64_t id = 0;
  ClassId class_id = 0;
  double cx = 0.0, cy = 0.0;
  double initial_width = 0.0, initial_height = 0.0;
  double scale = 1.0;
  double vx = 0.0, vy = 0.0;
  double cruise_vx = 0.0, cruise_vy = 0.0;
  double growth = 0.0;
  double turn = 0.0;          // sine of the heading change per frame (SceneSpec::turn_rate)
  double acceleration = 0.0;  // change of cruise speed per frame (SceneSpec::acceleration)
  double home_cy = 0.0;       // where it stands on entering; it comes back there
  int occlusion_frames_left = 0;
  std::vector<double> identity;  // unit vector, empty without embeddings

  Box box() const {
    return Box::fromCenter(cx, cy, initial_width * scale, initial_height * scale);
  }
};

Box clipToImage(const Box& box, double width, double height) {
  return {std::clamp(box.x1, 0.0, width), std::clamp(box.y1, 0.0, height),
          std::clamp(box.x2, 0.0, width), std::clamp(box.y2, 0.0, height)};
}

bool hasPositiveArea(const Box& box) { return box.x2 > box.x1 && box.y2 > box.y1; }

// The streams an object draws from every frame; the scene's objects share one set, re-entered
// objects another.
struct ObjectStreams {
  PortableRandom motion, occlusion, detection, embedding_noise;
};

// An object that left and will come back at `frame`.
struct AwayObject {
  SceneObject object;
  int frame = 0;
};

// "%.15g": std::to_string(double) would print 0.05 as "0.050000" in the error messages.
std::string formatNumber(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.15g", value);
  return buffer;
}

std::vector<double> randomUnitVector(PortableRandom& random, int dimension) {
  std::vector<double> vector(static_cast<std::size_t>(dimension));
  while (true) {
    double norm2 = 0.0;
    for (double& value : vector) {
      value = random.normal();
      norm2 += value * value;
    }
    if (norm2 > 0.0) {
      const double norm = std::sqrt(norm2);
      for (double& value : vector) value /= norm;
      return vector;
    }
  }
}

void requireInRange(double value, double low, double high, const char* field) {
  // Written so that NaN fails too.
  if (!(value >= low && value <= high)) {
    throw std::invalid_argument(std::string("SceneSpec.") + field + " = " + formatNumber(value) +
                                " is outside [" + formatNumber(low) + ", " + formatNumber(high) +
                                "]");
  }
}

void requireFinitePositive(double value, const char* field) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw std::invalid_argument(std::string("SceneSpec.") + field + " = " + formatNumber(value) +
                                " must be finite and > 0");
  }
}

void requireFiniteNonNegative(double value, const char* field) {
  if (!(std::isfinite(value) && value >= 0.0)) {
    throw std::invalid_argument(std::string("SceneSpec.") + field + " = " + formatNumber(value) +
                                " must be finite and >= 0");
  }
}

// Generates the scene frame by frame. Draws are made in a fixed order (frame, class, slot), and
// every object makes the same draws from each stream in every frame whether or not it is
// occluded, missed or clipped away, which is what keeps the streams independent of the rates.
class SceneGenerator {
 public:
  SceneGenerator(const SceneSpec& spec, const ClassNames& classes)
      : spec_(spec),
        classes_(classes),
        scene_streams_{{spec.seed, kMotionStream},
                       {spec.seed, kOcclusionStream},
                       {spec.seed, kDetectionStream},
                       {spec.seed, kEmbeddingNoiseStream}},
        return_streams_{{spec.seed, kReturnMotionStream},
                        {spec.seed, kReturnOcclusionStream},
                        {spec.seed, kReturnDetectionStream},
                        {spec.seed, kReturnEmbeddingNoiseStream}},
        identity_(spec.seed, kIdentityStream),
        false_positive_(spec.seed, kFalsePositiveStream),
        shuffle_(spec.seed, kShuffleStream),
        reentry_(spec.seed, kReentryStream),
        manoeuvre_(spec.seed, kManoeuvreStream) {
    for (int count : spec.objects_per_class) max_returning_ += static_cast<std::size_t>(count);
    for (std::size_t c = 0; c < classes.size(); ++c) {
      size_ranges_.push_back(sizeRangeFor(classes.name(static_cast<ClassId>(c))));
    }
  }

  Scene run() {
    Scene scene;
    scene.detections.name = "synthetic";
    scene.detections.first_frame = 0;
    scene.detections.frames.reserve(static_cast<std::size_t>(spec_.frames));

    std::vector<SceneObject> objects;
    for (std::size_t c = 0; c < spec_.objects_per_class.size(); ++c) {
      for (int slot = 0; slot < spec_.objects_per_class[c]; ++slot) {
        objects.push_back(createObject(static_cast<ClassId>(c), /*entering=*/false));
      }
    }

    for (int frame = 0; frame < spec_.frames; ++frame) {
      frame_detections_.clear();
      frame_embeddings_.clear();
      for (SceneObject& object : objects) {
        if (frame > 0) {
          move(object, scene_streams_.motion);
          if (!hasPositiveArea(clipToImage(object.box(), spec_.width, spec_.height))) {
            // Left the image: a new identity enters, keeping the per-class count constant.
            considerReturn(object, frame);
            object = createObject(object.class_id, /*entering=*/true);
          }
        }
        const bool occluded = advanceOcclusion(object, scene_streams_.occlusion);
        scene.ground_truth.push_back(groundTruthRow(object, frame, occluded));
        detect(object, occluded, scene_streams_);
      }
      advanceReturnedObjects(scene, frame);
      addFalsePositives();
      scene.detections.frames.push_back(shuffledFrame(frame));
    }
    return scene;
  }

 private:
  // Re-entry stream: 1 uniform + 1 integer at every departure, whatever the rate.
  void considerReturn(const SceneObject& object, int frame) {
    const bool returns = reentry_.bernoulli(spec_.reentry_rate);
    const int absence = reentry_.uniformInt(spec_.reentry_min_absence, spec_.reentry_max_absence);
    if (!returns || away_.size() + returned_.size() >= max_returning_) return;
    if (frame + absence >= spec_.frames) return;  // would come back after the end
    away_.push_back({object, frame + absence});
  }

  // The re-entered objects of this frame: those due come back (return motion stream: 6 uniforms
  // each), the others move and may leave again; each present one gets its row and detection, all
  // from the return streams.
  void advanceReturnedObjects(Scene& scene, int frame) {
    for (std::size_t i = 0; i < returned_.size();) {
      SceneObject& object = returned_[i];
      move(object, return_streams_.motion);
      if (hasPositiveArea(clipToImage(object.box(), spec_.width, spec_.height))) {
        ++i;
        continue;
      }
      considerReturn(object, frame);
      returned_.erase(returned_.begin() + static_cast<std::ptrdiff_t>(i));
    }
    for (std::size_t i = 0; i < away_.size();) {
      if (away_[i].frame != frame) {
        ++i;
        continue;
      }
      returned_.push_back(comeBack(away_[i].object));
      away_.erase(away_.begin() + static_cast<std::ptrdiff_t>(i));
    }
    for (SceneObject& object : returned_) {
      const bool occluded = advanceOcclusion(object, return_streams_.occlusion);
      scene.ground_truth.push_back(groundTruthRow(object, frame, occluded));
      detect(object, occluded, return_streams_);
    }
  }

  // The same object (id, class, size, identity) entering again from an edge, where it stood when
  // it first entered, with a new speed, heading and manoeuvre.
  SceneObject comeBack(SceneObject object) {
    PortableRandom& random = return_streams_.motion;
    const double speed = random.uniform(kMinSpeed, kMaxSpeed);
    const double direction = random.bernoulli(0.5) ? 1.0 : -1.0;
    const double vertical_speed = random.uniform(-kMaxVerticalSpeed, kMaxVerticalSpeed);
    const double entry_fraction = random.uniform(0.05, 0.5);
    object.turn = random.uniform(-spec_.turn_rate, spec_.turn_rate);
    object.acceleration = random.uniform(-spec_.acceleration, spec_.acceleration);
    const double width = object.box().width();
    object.cx = direction > 0.0 ? entry_fraction * width - width / 2.0
                                : spec_.width - entry_fraction * width + width / 2.0;
    object.cy = object.home_cy;
    object.cruise_vx = object.vx = direction * speed;
    object.cruise_vy = object.vy = vertical_speed;
    object.occlusion_frames_left = 0;
    return object;
  }

  // Motion stream: 9 uniforms; manoeuvre stream: 2 uniforms. A depth-like "nearness" sets both
  // the size and how low in the image the object stands, so near objects are big and at the
  // bottom, as in a road scene.
  SceneObject createObject(ClassId class_id, bool entering) {
    const SizeRange& range = size_ranges_[static_cast<std::size_t>(class_id)];
    PortableRandom& motion = scene_streams_.motion;
    const double nearness = motion.uniform();
    const double aspect = motion.uniform(1.0 - kAspectJitter, 1.0 + kAspectJitter);
    const double speed = motion.uniform(kMinSpeed, kMaxSpeed);
    const double direction = motion.bernoulli(0.5) ? 1.0 : -1.0;
    const double vertical_speed = motion.uniform(-kMaxVerticalSpeed, kMaxVerticalSpeed);
    const double growth = motion.uniform(-kMaxGrowth, kMaxGrowth);
    const double position = motion.uniform();
    const double entry_fraction = motion.uniform(0.05, 0.5);
    const double height_jitter = motion.uniform();

    SceneObject object;
    object.id = next_id_++;
    object.class_id = class_id;
    object.initial_width =
        (range.min_width + nearness * (range.max_width - range.min_width)) * aspect;
    object.initial_height =
        (range.min_height + nearness * (range.max_height - range.min_height)) / aspect;
    const double horizon = kHorizonFraction * spec_.height;
    const double bottom_fraction = std::min(1.0, 0.1 + 0.85 * nearness + 0.05 * height_jitter);
    const double bottom = horizon + bottom_fraction * (spec_.height - horizon);
    object.home_cy = object.cy = bottom - object.initial_height / 2.0;

    const double width = object.initial_width;
    if (!entering) {
      object.cx = width / 2.0 + position * (spec_.width - width);
    } else if (direction > 0.0) {
      object.cx = entry_fraction * width - width / 2.0;  // from the left edge, moving right
    } else {
      object.cx = spec_.width - entry_fraction * width + width / 2.0;  // from the right edge
    }
    object.cruise_vx = object.vx = direction * speed;
    object.cruise_vy = object.vy = vertical_speed;
    object.growth = growth;
    object.turn = manoeuvre_.uniform(-spec_.turn_rate, spec_.turn_rate);
    object.acceleration = manoeuvre_.uniform(-spec_.acceleration, spec_.acceleration);
    if (spec_.embedding_dim > 0) object.identity = randomUnitVector(identity_, spec_.embedding_dim);
    return object;
  }

  // The manoeuvre, on the cruise velocity: the heading turns by asin(turn) on the ground plane
  // (sqrt, not sin/cos, whose libm results are not portable), then the speed changes.
  static void steer(SceneObject& object) {
    const double s = object.turn, c = std::sqrt(1.0 - s * s);
    const double ground_vx = object.cruise_vx, ground_vy = object.cruise_vy / kGroundVerticalScale;
    double vx = c * ground_vx - s * ground_vy;
    double vy = s * ground_vx + c * ground_vy;
    const double speed = std::sqrt(vx * vx + vy * vy);
    if (speed > 0.0) {
      const double target = std::clamp(speed + object.acceleration, kMinCruiseSpeed, kMaxCruiseSpeed);
      vx *= target / speed;
      vy *= target / speed;
    }
    object.cruise_vx = vx;
    object.cruise_vy = vy * kGroundVerticalScale;
  }

  // `motion`: 3 normals.
  void move(SceneObject& object, PortableRandom& motion) {
    // Skipped without a manoeuvre, so such motion is bit for bit what it was before manoeuvres.
    if (object.turn != 0.0 || object.acceleration != 0.0) steer(object);
    object.vx += kCruisePull * (object.cruise_vx - object.vx) + kAccelerationStd * motion.normal();
    object.vy += kCruisePull * (object.cruise_vy - object.vy) +
                 kVerticalAccelerationStd * motion.normal();
    const double growth = object.growth + kGrowthJitterStd * motion.normal();
    object.scale = std::clamp(object.scale * (1.0 + growth), kMinScale, kMaxScale);
    object.cx += object.vx;
    object.cy += object.vy;
  }

  // `occlusion`: 1 uniform + 1 integer. Returns whether the object is occluded this frame.
  bool advanceOcclusion(SceneObject& object, PortableRandom& occlusion) {
    const bool starts = occlusion.bernoulli(spec_.occlusion_rate);
    const int length = occlusion.uniformInt(kMinOcclusionFrames, kMaxOcclusionFrames);
    if (object.occlusion_frames_left == 0 && starts) object.occlusion_frames_left = length;
    if (object.occlusion_frames_left == 0) return false;
    --object.occlusion_frames_left;
    return true;
  }

  io::TrackedBox groundTruthRow(const SceneObject& object, int frame, bool occluded) const {
    const Box box = object.box();
    const Box visible = clipToImage(box, spec_.width, spec_.height);
    const double visible_fraction = std::min(1.0, visible.area() / box.area());
    io::TrackedBox row;
    row.frame = frame;
    row.id = object.id;
    row.type = classes_.name(object.class_id);
    row.box = visible;
    row.score = 1.0;
    row.visibility = visible_fraction;
    row.truncated = visible == box ? 0 : (visible_fraction >= 0.5 ? 1 : 2);
    row.occluded = occluded ? 2 : 0;
    return row;
  }

  // Detection stream: 3 uniforms + 4 normals; embedding noise stream: embedding_dim normals.
  void detect(const SceneObject& object, bool occluded, ObjectStreams& streams) {
    PortableRandom& random = streams.detection;
    PortableRandom& noise = streams.embedding_noise;
    const bool missed = random.bernoulli(spec_.miss_rate);
    const Box truth = object.box();
    const double corner_std_x = spec_.box_noise * truth.width();
    const double corner_std_y = spec_.box_noise * truth.height();
    Box noisy{truth.x1 + corner_std_x * random.normal(),
              truth.y1 + corner_std_y * random.normal(),
              truth.x2 + corner_std_x * random.normal(),
              truth.y2 + corner_std_y * random.normal()};
    const double score = random.uniform(kTrueScoreMin, kTrueScoreMax);
    const bool flickers = random.bernoulli(spec_.flicker_rate);

    std::vector<float> embedding(static_cast<std::size_t>(spec_.embedding_dim));
    for (std::size_t i = 0; i < embedding.size(); ++i) {
      embedding[i] = static_cast<float>(
          object.identity[i] + spec_.embedding_noise * noise.normal());
    }

    if (occluded || missed) return;
    // Large noise on a small box can cross the corners; a detector would still report a box.
    if (noisy.x1 > noisy.x2) std::swap(noisy.x1, noisy.x2);
    if (noisy.y1 > noisy.y2) std::swap(noisy.y1, noisy.y2);
    const Box clipped = clipToImage(noisy, spec_.width, spec_.height);
    if (!hasPositiveArea(clipped)) return;

    Detection detection;
    detection.class_id = object.class_id;
    if (!spec_.flicker_to.empty() && flickers) {
      const int target = spec_.flicker_to[static_cast<std::size_t>(object.class_id)];
      if (target >= 0) detection.class_id = target;
    }
    detection.score = static_cast<float>(score);
    detection.box = clipped;
    frame_detections_.push_back(detection);
    frame_embeddings_.push_back(std::move(embedding));
  }

  // False positive stream only: a box of a random class's size anywhere in the image, with a
  // fresh random appearance that matches no identity.
  void addFalsePositives() {
    const int count = false_positive_.poisson(spec_.false_positive_rate);
    for (int i = 0; i < count; ++i) {
      const ClassId class_id =
          static_cast<ClassId>(false_positive_.below(static_cast<std::uint32_t>(classes_.size())));
      const SizeRange& range = size_ranges_[static_cast<std::size_t>(class_id)];
      const double nearness = false_positive_.uniform();
      const double width = range.min_width + nearness * (range.max_width - range.min_width);
      const double height = range.min_height + nearness * (range.max_height - range.min_height);
      const double cx = width / 2.0 + false_positive_.uniform() * (spec_.width - width);
      const double cy = height / 2.0 + false_positive_.uniform() * (spec_.height - height);
      const double score = false_positive_.uniform(kFalseScoreMin, kFalseScoreMax);

      std::vector<float> embedding;
      if (spec_.embedding_dim > 0) {
        const std::vector<double> direction =
            randomUnitVector(false_positive_, spec_.embedding_dim);
        for (double value : direction) {
          embedding.push_back(
              static_cast<float>(value + spec_.embedding_noise * false_positive_.normal()));
        }
      }

      const Box clipped =
          clipToImage(Box::fromCenter(cx, cy, width, height), spec_.width, spec_.height);
      if (!hasPositiveArea(clipped)) continue;
      Detection detection;
      detection.class_id = class_id;
      detection.score = static_cast<float>(score);
      detection.box = clipped;
      frame_detections_.push_back(detection);
      frame_embeddings_.push_back(std::move(embedding));
    }
  }

  // Shuffle stream: detections were collected in object order, which would give a tracker the
  // identities for free; a seeded permutation hides it.
  Frame shuffledFrame(int frame_number) {
    std::vector<std::size_t> order(frame_detections_.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    shuffle_.shuffle(order);

    Frame frame;
    frame.number = frame_number;
    frame.detections.reserve(order.size());
    for (std::size_t index : order) frame.detections.push_back(frame_detections_[index]);
    if (spec_.embedding_dim > 0) {
      frame.embeddings.resize(static_cast<Eigen::Index>(order.size()), spec_.embedding_dim);
      for (std::size_t row = 0; row < order.size(); ++row) {
        const std::vector<float>& embedding = frame_embeddings_[order[row]];
        for (int col = 0; col < spec_.embedding_dim; ++col) {
          frame.embeddings(static_cast<Eigen::Index>(row), col) =
              embedding[static_cast<std::size_t>(col)];
        }
      }
    }
    return frame;
  }

  const SceneSpec& spec_;
  const ClassNames& classes_;
  std::vector<SizeRange> size_ranges_;
  ObjectStreams scene_streams_, return_streams_;
  PortableRandom identity_, false_positive_, shuffle_, reentry_, manoeuvre_;
  std::int64_t next_id_ = 1;
  // Objects that left and will come back, and those back in the image (bounded together by
  // max_returning_, the scene's object count).
  std::vector<AwayObject> away_;
  std::vector<SceneObject> returned_;
  std::size_t max_returning_ = 0;
  // The current frame's detections and embeddings, in generation order.
  std::vector<Detection> frame_detections_;
  std::vector<std::vector<float>> frame_embeddings_;
};

}  // namespace

ObjectShape shapeOf(const std::string& class_name) {
  const std::string name = toLower(class_name);
  if (name == "car" || name == "van" || name == "truck" || name == "tram") return ObjectShape::Vehicle;
  if (name == "pedestrian" || name == "person" || name == "person_sitting") return ObjectShape::Person;
  if (name == "cyclist") return ObjectShape::Cyclist;
  return ObjectShape::Generic;
}

void validateSceneSpec(const SceneSpec& spec, const ClassNames& classes) {
  if (classes.empty()) throw std::invalid_argument("SceneSpec: there are no classes");
  if (spec.objects_per_class.size() != classes.size()) {
    throw std::invalid_argument("SceneSpec.objects_per_class has " +
                                std::to_string(spec.objects_per_class.size()) +
                                " entries but there are " + std::to_string(classes.size()) +
                                " classes");
  }
  std::int64_t total_objects = 0;
  for (std::size_t c = 0; c < spec.objects_per_class.size(); ++c) {
    const int count = spec.objects_per_class[c];
    if (count < 0 || count > kMaxObjectsPerClass) {
      throw std::invalid_argument("SceneSpec.objects_per_class[" + std::to_string(c) + "] (" +
                                  classes.name(static_cast<ClassId>(c)) + ") = " +
                                  std::to_string(count) + " is outside [0, " +
                                  std::to_string(kMaxObjectsPerClass) + "]");
    }
    total_objects += count;
  }
  if (spec.frames < 1 || spec.frames > kMaxFrames) {
    throw std::invalid_argument("SceneSpec.frames = " + std::to_string(spec.frames) +
                                " is outside [1, " + std::to_string(kMaxFrames) + "]");
  }
  requireFinitePositive(spec.width, "width");
  requireFinitePositive(spec.height, "height");
  requireInRange(spec.miss_rate, 0.0, 1.0, "miss_rate");
  requireInRange(spec.occlusion_rate, 0.0, 1.0, "occlusion_rate");
  requireInRange(spec.false_positive_rate, 0.0, kMaxFalsePositiveRate, "false_positive_rate");
  requireInRange(spec.flicker_rate, 0.0, 1.0, "flicker_rate");
  requireInRange(spec.reentry_rate, 0.0, 1.0, "reentry_rate");
  for (const auto& [absence, field] : {std::pair{spec.reentry_min_absence, "reentry_min_absence"},
                                       std::pair{spec.reentry_max_absence, "reentry_max_absence"}}) {
    if (absence < 1 || absence > kMaxFrames) {
      throw std::invalid_argument(std::string("SceneSpec.") + field + " = " + std::to_string(absence) +
                                  " is outside [1, " + std::to_string(kMaxFrames) + "]");
    }
  }
  if (spec.reentry_min_absence > spec.reentry_max_absence) {
    throw std::invalid_argument("SceneSpec.reentry_min_absence = " + std::to_string(spec.reentry_min_absence) +
                                " is more than reentry_max_absence = " +
                                std::to_string(spec.reentry_max_absence));
  }
  requireInRange(spec.turn_rate, 0.0, kMaxTurnRate, "turn_rate");
  requireInRange(spec.acceleration, 0.0, kMaxAcceleration, "acceleration");
  requireFiniteNonNegative(spec.box_noise, "box_noise");
  requireFiniteNonNegative(spec.embedding_noise, "embedding_noise");
  if (spec.embedding_dim < 0 || spec.embedding_dim > kMaxEmbeddingDim) {
    throw std::invalid_argument("SceneSpec.embedding_dim = " + std::to_string(spec.embedding_dim) +
                                " is outside [0, " + std::to_string(kMaxEmbeddingDim) + "]");
  }
  // Bounds on the output size, once every factor is known to be in range. Returning objects are
  // at most as many as the scene's.
  if (spec.reentry_rate > 0.0) total_objects *= 2;
  const double object_frames =
      (static_cast<double>(total_objects) + spec.false_positive_rate) * spec.frames;
  if (object_frames > kMaxObjectFrames) {
    throw std::invalid_argument(
        "SceneSpec: (" + std::to_string(total_objects) +
        (spec.reentry_rate > 0.0 ? " objects, counting those re-entering, + " : " objects + ") +
        formatNumber(spec.false_positive_rate) + " false positives) times " +
        std::to_string(spec.frames) + " frames exceeds the limit of " +
        formatNumber(kMaxObjectFrames) + " object-frames");
  }
  if (object_frames * spec.embedding_dim > kMaxEmbeddingValues) {
    throw std::invalid_argument("SceneSpec: " + formatNumber(object_frames) +
                                " object-frames times embedding_dim " +
                                std::to_string(spec.embedding_dim) + " exceeds the limit of " +
                                formatNumber(kMaxEmbeddingValues) + " embedding values");
  }
  if (!spec.flicker_to.empty()) {
    if (spec.flicker_to.size() != classes.size()) {
      throw std::invalid_argument("SceneSpec.flicker_to has " +
                                  std::to_string(spec.flicker_to.size()) +
                                  " entries but there are " + std::to_string(classes.size()) +
                                  " classes (leave it empty for no flicker)");
    }
    for (std::size_t c = 0; c < spec.flicker_to.size(); ++c) {
      const int target = spec.flicker_to[c];
      if (target < -1 || target >= static_cast<int>(classes.size())) {
        throw std::invalid_argument("SceneSpec.flicker_to[" + std::to_string(c) + "] = " +
                                    std::to_string(target) +
                                    " is not a class id (0.." +
                                    std::to_string(classes.size() - 1) + ") or -1");
      }
    }
  }
}

Scene generateScene(const SceneSpec& spec, const ClassNames& classes) {
  validateSceneSpec(spec, classes);
  return SceneGenerator(spec, classes).run();
}

}  // namespace cort::synth
