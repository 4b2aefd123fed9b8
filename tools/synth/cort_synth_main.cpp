// cort-synth: writes a deterministic synthetic multi-class scene (detections, embeddings and
// ground truth) in the formats cort-track reads. See --help.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "cort/app/common_options.hpp"
#include "cort/app/option_checks.hpp"
#include "cort/app/output_file.hpp"
#include "cort/tracker/class_names.hpp"
#include "cort/io/formats.hpp"
#include "cort/synth/scene_renderer.hpp"
#include "cort/synth/synthetic_scene.hpp"

namespace {

constexpr int kExitWriteError = 1;
constexpr int kExitBadOptions = 2;

// Thrown for option values CLI11 accepts syntactically but that make no scene.
class OptionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::string_view trim(std::string_view text) {
  const auto blank = [](char c) { return c == ' ' || c == '\t'; };
  while (!text.empty() && blank(text.front())) text.remove_prefix(1);
  while (!text.empty() && blank(text.back())) text.remove_suffix(1);
  return text;
}

// "a, b,c" -> {"a", "b", "c"}; an empty or all-blank list is no items.
std::vector<std::string> splitList(std::string_view list) {
  std::vector<std::string> items;
  if (trim(list).empty()) return items;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = list.find(',', start);
    items.emplace_back(trim(list.substr(start, comma - start)));
    if (comma == std::string_view::npos) return items;
    start = comma + 1;
  }
}

std::string joinNames(const cort::ClassNames& classes) {
  std::string text;
  for (const std::string& name : classes.names()) text += (text.empty() ? "" : ",") + name;
  return text;
}

cort::ClassNames parseClasses(const std::string& list) {
  const std::vector<std::string> names = splitList(list);
  if (names.empty()) throw OptionError("--classes: no class names given");
  for (const std::string& name : names) {
    if (name.empty()) throw OptionError("--classes '" + list + "': empty class name");
    if (name.find_first_of(" \t") != std::string::npos) {
      throw OptionError("--classes: '" + name + "' contains whitespace (KITTI files are "
                        "whitespace-separated)");
    }
    // The KITTI reader skips DontCare rows, so such detections would silently vanish.
    if (cort::ClassNames({"DontCare"}).find(name)) {
      throw OptionError("--classes: 'DontCare' is reserved by the KITTI format");
    }
  }
  try {
    return cort::ClassNames(names);
  } catch (const std::invalid_argument& error) {
    throw OptionError(std::string("--classes: ") + error.what());
  }
}

std::vector<int> parseCounts(const std::string& list, const cort::ClassNames& classes) {
  std::vector<int> counts;
  for (const std::string& item : splitList(list)) {
    int value = 0;
    const char* end = item.data() + item.size();
    const auto [parsed_end, error] = std::from_chars(item.data(), end, value);
    if (item.empty() || error != std::errc() || parsed_end != end || value < 0) {
      throw OptionError("--objects '" + list + "': '" + item +
                        "' is not a non-negative integer");
    }
    counts.push_back(value);
  }
  if (counts.size() != classes.size()) {
    throw OptionError("--objects gives " + std::to_string(counts.size()) +
                      " counts but --classes names " + std::to_string(classes.size()) +
                      " classes; give one count per class, in the same order");
  }
  return counts;
}

// "Car:Van,Cyclist:Pedestrian" -> flicker_to by class id (empty when the list is empty).
std::vector<int> parseFlicker(const std::string& list, const cort::ClassNames& classes) {
  const std::vector<std::string> pairs = splitList(list);
  if (pairs.empty()) return {};
  std::vector<int> flicker_to(classes.size(), -1);
  const auto lookup = [&](std::string_view name, const std::string& pair) {
    const std::optional<cort::ClassId> id = classes.find(name);
    if (!id) {
      throw OptionError("--flicker '" + pair + "': unknown class '" + std::string(name) +
                        "' (--classes is " + joinNames(classes) + ")");
    }
    return *id;
  };
  for (const std::string& pair : pairs) {
    const std::size_t colon = pair.find(':');
    if (colon == std::string::npos) {
      throw OptionError("--flicker '" + pair + "': expected FROM:TO, e.g. Car:Van");
    }
    const cort::ClassId from = lookup(trim(std::string_view(pair).substr(0, colon)), pair);
    const cort::ClassId to = lookup(trim(std::string_view(pair).substr(colon + 1)), pair);
    if (flicker_to[static_cast<std::size_t>(from)] != -1) {
      throw OptionError("--flicker: class '" + classes.name(from) + "' is given twice");
    }
    flicker_to[static_cast<std::size_t>(from)] = to;
  }
  return flicker_to;
}

// "--reentry-absence MIN,MAX" into the spec (validateSceneSpec checks the range).
void parseAbsence(const std::string& text, cort::synth::SceneSpec& spec) {
  const std::vector<std::string> items = splitList(text);
  int values[2] = {0, 0};
  bool good = items.size() == 2;
  for (std::size_t i = 0; good && i < 2; ++i) {
    const char* end = items[i].data() + items[i].size();
    const auto [parsed_end, error] = std::from_chars(items[i].data(), end, values[i]);
    good = !items[i].empty() && error == std::errc() && parsed_end == end;
  }
  if (!good) throw OptionError("--reentry-absence '" + text + "': expected MIN,MAX frames, e.g. 20,80");
  if (values[0] < 1 || values[0] > values[1] || values[1] > cort::synth::kMaxFrames)
    throw OptionError("--reentry-absence '" + text + "': needs 1 <= MIN <= MAX <= " +
                      std::to_string(cort::synth::kMaxFrames));
  spec.reentry_min_absence = values[0];
  spec.reentry_max_absence = values[1];
}

// Shortest text that reads back as the same double, so the regenerate command is exact.
std::string exactNumber(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string shellQuote(const std::string& argument) {
  constexpr const char* kSafe =
      "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+./:,=@%";
  const bool safe = !argument.empty() && argument.find_first_not_of(kSafe) == std::string::npos;
  if (safe) return argument;
  std::string quoted = "'";
  for (char c : argument) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

std::string joinCounts(const std::vector<int>& counts) {
  std::string text;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    text += (i ? "," : "") + std::to_string(counts[i]);
  }
  return text;
}

std::string flickerText(const std::vector<int>& flicker_to, const cort::ClassNames& classes) {
  std::string text;
  for (std::size_t c = 0; c < flicker_to.size(); ++c) {
    if (flicker_to[c] < 0) continue;
    text += (text.empty() ? "" : ",") + classes.name(static_cast<cort::ClassId>(c)) + ":" +
            classes.name(flicker_to[c]);
  }
  return text;
}

// Every option spelled out (not just the ones given), so the command still reproduces the scene
// if a default changes.
std::string regenerateCommand(const cort::synth::SceneSpec& spec, const cort::ClassNames& classes,
                              const std::string& render_args, const std::string& output) {
  std::string command = "cort-synth";
  const auto add = [&](const char* option, const std::string& value) {
    command += std::string(" ") + option + " " + shellQuote(value);
  };
  add("--classes", joinNames(classes));
  add("--objects", joinCounts(spec.objects_per_class));
  add("--frames", std::to_string(spec.frames));
  add("--width", exactNumber(spec.width));
  add("--height", exactNumber(spec.height));
  add("--miss-rate", exactNumber(spec.miss_rate));
  add("--occlusion-rate", exactNumber(spec.occlusion_rate));
  add("--fp-rate", exactNumber(spec.false_positive_rate));
  add("--flicker", flickerText(spec.flicker_to, classes));
  add("--flicker-rate", exactNumber(spec.flicker_rate));
  add("--box-noise", exactNumber(spec.box_noise));
  add("--embedding-dim", std::to_string(spec.embedding_dim));
  add("--embedding-noise", exactNumber(spec.embedding_noise));
  // Re-entry and manoeuvres only when used: scenes without them keep the command (and scene.txt)
  // they had before these options existed.
  if (spec.reentry_rate > 0.0) {
    add("--reentry-rate", exactNumber(spec.reentry_rate));
    add("--reentry-absence", std::to_string(spec.reentry_min_absence) + "," +
                                 std::to_string(spec.reentry_max_absence));
  }
  if (spec.turn_rate > 0.0) add("--turn-rate", exactNumber(spec.turn_rate));
  if (spec.acceleration > 0.0) add("--acceleration", exactNumber(spec.acceleration));
  add("--seed", std::to_string(spec.seed));
  command += render_args;
  add("--output", output);
  return command;
}

// scene.txt's lines for re-entry and manoeuvres, only when used (as in regenerateCommand).
std::string reentryText(const cort::synth::SceneSpec& spec) {
  std::string text;
  if (spec.reentry_rate > 0.0)
    text += "reentry_rate: " + exactNumber(spec.reentry_rate) + "\nreentry_absence: " +
            std::to_string(spec.reentry_min_absence) + ".." + std::to_string(spec.reentry_max_absence) + " frames\n";
  if (spec.turn_rate > 0.0) text += "turn_rate: " + exactNumber(spec.turn_rate) + "\n";
  if (spec.acceleration > 0.0) text += "acceleration: " + exactNumber(spec.acceleration) + "\n";
  return text;
}

std::string describeScene(const cort::synth::SceneSpec& spec, const cort::ClassNames& classes,
                          const cort::synth::Scene& scene, const std::string& render_args,
                          const std::string& output) {
  std::size_t detection_count = 0;
  for (const cort::Frame& frame : scene.detections.frames) {
    detection_count += frame.detections.size();
  }
  std::int64_t identities = 0;
  for (const cort::io::TrackedBox& row : scene.ground_truth) {
    identities = std::max(identities, row.id);  // ids are 1..N
  }
  const std::string flicker = flickerText(spec.flicker_to, classes);

  std::ostringstream text;
  text << "description: synthetic multi-class scene written by cort-synth\n"
       << "command: " << regenerateCommand(spec, classes, render_args, output) << "\n"
       << "classes: " << joinNames(classes) << "\n"
       << "objects_per_class: " << joinCounts(spec.objects_per_class) << "\n"
       << "frames: " << spec.frames << " (numbered 0.." << spec.frames - 1 << ")\n"
       << "image_size: " << exactNumber(spec.width) << "x" << exactNumber(spec.height) << "\n"
       << "miss_rate: " << exactNumber(spec.miss_rate) << "\n"
       << "occlusion_rate: " << exactNumber(spec.occlusion_rate) << "\n"
       << "false_positive_rate: " << exactNumber(spec.false_positive_rate) << "\n"
       << "flicker: " << (flicker.empty() ? "none" : flicker) << "\n"
       << "flicker_rate: " << exactNumber(spec.flicker_rate) << "\n"
       << "box_noise: " << exactNumber(spec.box_noise) << "\n"
       << "embedding_dim: " << spec.embedding_dim << "\n"
       << "embedding_noise: " << exactNumber(spec.embedding_noise) << "\n"
       << reentryText(spec)
       << "seed: " << spec.seed << "\n"
       << "detections: " << detection_count << "\n"
       << "ground_truth_rows: " << scene.ground_truth.size() << "\n"
       << "identities: " << identities << "\n"
       << "files: detections.txt gt.txt" << (spec.embedding_dim > 0 ? " embeddings.csv" : "")
       << " scene.txt\n";
  return text.str();
}


// --preset: the class mixes of the paper's experiments (Car, Pedestrian, Cyclist counts), a
// crowded scene, and the (2,2,2) mix with objects that come back and curve (`reentry`). A
// preset's re-entry and manoeuvre values apply unless their options are given.
struct ScenePreset {
  const char* name;
  const char* objects;
  double reentry_rate = 0.0, turn_rate = 0.0, acceleration = 0.0;
};
constexpr ScenePreset kPresets[] = {
    {"mix-2-2-2", "2,2,2"}, {"mix-3-2-1", "3,2,1"}, {"mix-1-1-4", "1,1,4"}, {"mix-6-0-0", "6,0,0"},
    {"mix-0-0-6", "0,0,6"}, {"mix-3-3-3", "3,3,3"}, {"mix-4-4-4", "4,4,4"}, {"crowded", "10,12,6"},
    {"reentry", "2,2,2", 0.8, 0.01, 0.02},
};

std::string presetNames() {
  std::string names;
  for (const ScenePreset& p : kPresets) names += (names.empty() ? "" : ", ") + std::string(p.name);
  return names;
}

enum class RenderMode { None, Png, Video, Both };

// The rendered clip, as a MOTChallenge sequence in DIR: img1/000001.png... (Png, Both),
// video.avi (Video, Both: Motion-JPEG, OpenCV's own encoder), gt/gt.txt and seqinfo.ini. The
// ground truth gets the rendered occlusions (applyRenderedVisibility), also in `ground_truth`.
void renderScene(const std::filesystem::path& directory, const std::string& name, RenderMode mode, double fps,
                 double sensor_noise, const cort::synth::SceneSpec& spec, const cort::ClassNames& classes,
                 std::vector<cort::io::TrackedBox>& ground_truth) {
  const int width = static_cast<int>(std::lround(spec.width)), height = static_cast<int>(std::lround(spec.height));
  const cort::synth::SceneRenderer renderer(width, height, classes, {spec.seed, sensor_noise});
  const bool png = mode == RenderMode::Png || mode == RenderMode::Both;
  const bool video = mode == RenderMode::Video || mode == RenderMode::Both;
  std::error_code error;
  if (png) std::filesystem::create_directories(directory / "img1", error);
  if (error) throw std::runtime_error("cannot create " + (directory / "img1").string() + ": " + error.message());
  std::filesystem::create_directories(directory / "gt", error);
  if (error) throw std::runtime_error("cannot create " + (directory / "gt").string() + ": " + error.message());
  cv::VideoWriter writer;
  const std::string video_path = (directory / "video.avi").string();
  if (video && !writer.open(video_path, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps,
                            cv::Size(width, height)))
    throw std::runtime_error("cannot write " + video_path);
  std::size_t begin = 0;
  int reported = 0;
  for (int f = 0; f < spec.frames; ++f) {
    std::size_t end = begin;
    while (end < ground_truth.size() && ground_truth[end].frame == f) ++end;
    std::vector<cort::io::TrackedBox> rows(ground_truth.begin() + static_cast<std::ptrdiff_t>(begin),
                                           ground_truth.begin() + static_cast<std::ptrdiff_t>(end));
    const cort::synth::RenderedFrame rendered = renderer.render(f, rows);
    cort::synth::applyRenderedVisibility(rows, rendered.visible);
    std::copy(rows.begin(), rows.end(), ground_truth.begin() + static_cast<std::ptrdiff_t>(begin));
    begin = end;
    if (png) {
      char file[32];
      std::snprintf(file, sizeof file, "%06d.png", f + 1);
      const std::string path = (directory / "img1" / file).string();
      if (!cv::imwrite(path, rendered.image)) throw std::runtime_error("cannot write " + path);
    }
    if (video) writer.write(rendered.image);
    // Progress, at every tenth of a clip of 100 frames or more.
    const int tenth = spec.frames >= 100 ? (f + 1) * 10 / spec.frames : 0;
    if (tenth > reported) {
      reported = tenth;
      std::cerr << "cort-synth: rendered " << f + 1 << "/" << spec.frames << " frames\n";
    }
  }
  writer.release();
  // MOTChallenge numbers frames from 1; the class column is the class id + 1.
  std::vector<cort::io::TrackedBox> mot = ground_truth;
  for (cort::io::TrackedBox& row : mot) {
    row.frame += 1;
    row.mot_class = static_cast<int>(*classes.find(row.type)) + 1;
    row.score = 1.0;
  }
  cort::app::writeFile(directory / "gt" / "gt.txt", [&](std::ostream& out) { cort::io::writeMotTracks(out, mot); });
  cort::app::writeFile(directory / "seqinfo.ini", [&](std::ostream& out) {
    out << "[Sequence]\nname=" << name << "\nimDir=img1\nframeRate=" << exactNumber(fps)
        << "\nseqLength=" << spec.frames << "\nimWidth=" << width << "\nimHeight=" << height << "\nimExt=.png\n";
  });
}

constexpr const char* kFooter = R"(Output files (in --output DIR, created if missing; overwritten):
  detections.txt  detections in KITTI tracking label_02 layout, 0-based frames, score in the
                  last column (true detections 0.5..1, false positives 0.05..0.45), rows of one
                  frame in a shuffled order; frames without detections have no rows
  embeddings.csv  frame,index,v0..vD-1 per detection (index = its row within the frame in
                  detections.txt); only when --embedding-dim > 0
  gt.txt          ground truth in KITTI label_02 layout: every object in every frame it is in
                  the image, box clipped to the image, id >= 1, occluded = 2 while occluded
  scene.txt       the parameters (key: value per line), counts, and the exact command that
                  regenerates the scene
With --render (the scene drawn as camera frames, a MOTChallenge sequence in the same DIR):
  img1/000001.png ...  the frames (png, both), numbered from 1
  video.avi       the frames as Motion-JPEG at --fps (video, both)
  gt/gt.txt       ground truth in MOT gt layout (frames from 1, class = class id + 1)
  seqinfo.ini     name, frame rate, length and size
  Objects are drawn far to near (a lower box bottom is nearer), so they occlude each other: gt.txt
  and gt/gt.txt then give each object's rendered visibility (its visible outline fraction times
  the in-image fraction) and KITTI's occluded level from it (0: 95% or more shown, 1: half, 2: less).

The same options give byte-identical files on every platform.
Exit status: 0 success (also --help, --version), 1 output could not be written, 2 bad option values.

Example (the README demo scene, about 620 kB):
  cort-synth --classes Car,Pedestrian,Cyclist --objects 4,3,2 --frames 200 --embedding-dim 16 \
             --flicker Cyclist:Pedestrian --flicker-rate 0.1 --seed 1 --output demo
)";

int run(int argc, char** argv) {
  cort::synth::SceneSpec spec;
  std::string classes_text = "Car,Pedestrian,Cyclist";
  std::string objects_text = "4,3,2";
  std::string flicker_text;
  spec.flicker_rate = 0.1;
  std::string output;
  std::string preset;
  std::string render_text = "none";
  double fps = 10.0;
  double sensor_noise = 2.0;
  std::string reentry_absence_text = std::to_string(spec.reentry_min_absence) + "," +
                                     std::to_string(spec.reentry_max_absence);

  CLI::App app{
      "cort-synth: writes a deterministic synthetic multi-class tracking scene: objects of each "
      "class moving at constant velocity with small random accelerations (or, with --turn-rate "
      "and --acceleration, curving and speeding up or slowing down), replaced by new "
      "identities entering from an edge when they leave the image (and, with --reentry-rate, "
      "coming back later themselves), and the detections a "
      "detector would report for them (misses, occlusions, false positives, class flicker, "
      "noisy boxes and appearance embeddings).",
      "cort-synth"};
  app.footer(kFooter);
  cort::app::addVersionFlag(app);
  // The shared option checks (cort/app/option_checks.hpp); validateSceneSpec checks the same
  // bounds again, these give the message in the option's own terms.
  using cort::app::numberIn;
  const CLI::Validator positive = cort::app::positiveNumber();
  const CLI::Validator non_negative = cort::app::nonNegativeNumber();
  const CLI::Validator probability = numberIn(0.0, 1.0);
  app.add_option("--classes", classes_text,
                 "Comma-separated class names; the position is the class id. Car/Van/Truck/Tram, "
                 "Pedestrian/Person and Cyclist get KITTI-like box sizes, others a generic size")
      ->capture_default_str();
  app.add_option("--objects", objects_text,
                 "Comma-separated number of concurrent objects per class, same order as --classes")
      ->capture_default_str();
  app.add_option("--frames", spec.frames, "Number of frames (1.." +
                                              std::to_string(cort::synth::kMaxFrames) + ")")
      ->check(numberIn(1, cort::synth::kMaxFrames))
      ->capture_default_str();
  app.add_option("--width", spec.width, "Image width in pixels")
      ->check(positive)
      ->capture_default_str();
  app.add_option("--height", spec.height, "Image height in pixels")
      ->check(positive)
      ->capture_default_str();
  app.add_option("--miss-rate", spec.miss_rate,
                 "Probability (0..1) that a visible object is not detected in a frame")
      ->check(probability)
      ->capture_default_str();
  app.add_option("--occlusion-rate", spec.occlusion_rate,
                 "Probability (0..1) per frame that an object starts an occlusion of 5..25 frames "
                 "without detections")
      ->check(probability)
      ->capture_default_str();
  app.add_option("--fp-rate", spec.false_positive_rate,
                 "Expected false detections per frame (Poisson mean, 0.." +
                     std::to_string(static_cast<int>(cort::synth::kMaxFalsePositiveRate)) +
                     "), random class, low score")
      ->check(numberIn(0.0, cort::synth::kMaxFalsePositiveRate))
      ->capture_default_str();
  app.add_option("--flicker", flicker_text,
                 "Class flicker as comma-separated FROM:TO class names, e.g. Car:Van: a true "
                 "detection of FROM is reported as TO with probability --flicker-rate "
                 "(default: none)");
  app.add_option("--flicker-rate", spec.flicker_rate,
                 "Probability (0..1) of a flicker for classes listed in --flicker")
      ->check(probability)
      ->capture_default_str();
  app.add_option("--box-noise", spec.box_noise,
                 "Std of the detection corner noise, relative to the box size")
      ->check(non_negative)
      ->capture_default_str();
  app.add_option("--embedding-dim", spec.embedding_dim,
                 "Appearance embedding dimension (0.." +
                     std::to_string(cort::synth::kMaxEmbeddingDim) + "; 0 = no embeddings.csv)")
      ->check(numberIn(0, cort::synth::kMaxEmbeddingDim))
      ->capture_default_str();
  app.add_option("--embedding-noise", spec.embedding_noise,
                 "Std of the gaussian noise added per component to a detection's unit identity "
                 "vector")
      ->check(non_negative)
      ->capture_default_str();
  app.add_option("--reentry-rate", spec.reentry_rate,
                 "Probability (0..1) that an object leaving the image comes back later: the same id "
                 "and look, from either edge, after --reentry-absence frames (0: never; its slot "
                 "gets a new identity either way)")
      ->check(probability)
      ->capture_default_str();
  app.add_option("--reentry-absence", reentry_absence_text,
                 "MIN,MAX frames a returning object stays away (1.." + std::to_string(cort::synth::kMaxFrames) + ")")
      ->capture_default_str();
  app.add_option("--turn-rate", spec.turn_rate,
                 "Non-linear motion: each object turns its heading by a constant amount per frame, "
                 "uniform within +-this (about radians, 0.." + exactNumber(cort::synth::kMaxTurnRate) +
                     "; 0: straight)")
      ->check(numberIn(0.0, cort::synth::kMaxTurnRate))
      ->capture_default_str();
  app.add_option("--acceleration", spec.acceleration,
                 "Non-linear motion: each object's cruise speed changes by a constant amount per "
                 "frame, uniform within +-this (pixels/frame^2, 0.." +
                     exactNumber(cort::synth::kMaxAcceleration) + "; 0: constant)")
      ->check(numberIn(0.0, cort::synth::kMaxAcceleration))
      ->capture_default_str();
  app.add_option("--seed", spec.seed, "Random seed (0..4294967295)")->capture_default_str();
  app.add_option("--output", output, "Output directory (created if missing)")->required();
  app.add_option("--preset", preset,
                 "Class mix: Car, Pedestrian and Cyclist counts of the paper's experiments, a crowded "
                 "scene, or reentry (2,2,2 with --reentry-rate 0.8 --turn-rate 0.01 --acceleration 0.02 "
                 "unless given); sets --classes Car,Pedestrian,Cyclist and --objects (" + presetNames() + ")")
      ->check(CLI::IsMember([] {
        std::vector<std::string> names;
        for (const ScenePreset& p : kPresets) names.emplace_back(p.name);
        return names;
      }()))
      ->excludes(app.get_option("--classes"))
      ->excludes(app.get_option("--objects"));
  app.add_option("--render", render_text, "Draw the scene as camera frames: none, png, video or both (see below)")
      ->check(CLI::IsMember({"none", "png", "video", "both"}))
      ->capture_default_str();
  app.add_option("--fps", fps, "Frame rate of the rendered clip (video.avi, seqinfo.ini)")
      ->check(numberIn(0.1, 1000.0))
      ->capture_default_str();
  app.add_option("--sensor-noise", sensor_noise, "Std of the per-pixel noise of each rendered frame (grey levels)")
      ->check(numberIn(0.0, 100.0))
      ->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    if (error.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) {
      return app.exit(error);  // --help, --version
    }
    std::cerr << "cort-synth: " << error.what() << "\nRun 'cort-synth --help' for usage.\n";
    return kExitBadOptions;
  }

  for (const ScenePreset& p : kPresets)
    if (preset == p.name) {
      classes_text = "Car,Pedestrian,Cyclist";
      objects_text = p.objects;
      if (app.count("--reentry-rate") == 0) spec.reentry_rate = p.reentry_rate;
      if (app.count("--turn-rate") == 0) spec.turn_rate = p.turn_rate;
      if (app.count("--acceleration") == 0) spec.acceleration = p.acceleration;
    }
  const RenderMode render = render_text == "png"     ? RenderMode::Png
                            : render_text == "video" ? RenderMode::Video
                            : render_text == "both"  ? RenderMode::Both
                                                     : RenderMode::None;
  cort::ClassNames classes;
  try {
    classes = parseClasses(classes_text);
    spec.objects_per_class = parseCounts(objects_text, classes);
    spec.flicker_to = parseFlicker(flicker_text, classes);
    parseAbsence(reentry_absence_text, spec);
    if (output.empty()) throw OptionError("--output: empty directory name");
    const auto renderable = [](double side) {
      return side >= cort::synth::kMinRenderSide && side <= cort::synth::kMaxRenderSide;
    };
    if (render != RenderMode::None && (!renderable(spec.width) || !renderable(spec.height)))
      throw OptionError("--render: render size " + exactNumber(spec.width) + "x" + exactNumber(spec.height) +
                        " is outside [" + std::to_string(cort::synth::kMinRenderSide) + ", " +
                        std::to_string(cort::synth::kMaxRenderSide) + "] pixels per side");
    cort::synth::validateSceneSpec(spec, classes);
  } catch (const std::exception& error) {  // OptionError or std::invalid_argument
    std::cerr << "cort-synth: " << error.what() << "\nRun 'cort-synth --help' for usage.\n";
    return kExitBadOptions;
  }

  cort::synth::Scene scene = cort::synth::generateScene(spec, classes);
  // Rendering changes gt.txt (rendered visibility), so scene.txt's command says how it was made.
  const std::string render_args = render == RenderMode::None
                                      ? std::string()
                                      : " --render " + render_text + " --fps " + exactNumber(fps) +
                                            " --sensor-noise " + exactNumber(sensor_noise);

  try {
    const std::filesystem::path directory(output);
    std::error_code error;
    std::filesystem::create_directories(directory, error);
    if (error || !std::filesystem::is_directory(directory)) {
      throw std::runtime_error("cannot create output directory " + output +
                               (error ? ": " + error.message() : ""));
    }
    cort::app::writeFile(directory / "detections.txt", [&](std::ostream& out) {
      cort::io::writeKittiDetections(out, scene.detections, classes);
    });
    const std::filesystem::path embeddings_path = directory / "embeddings.csv";
    if (spec.embedding_dim > 0) {
      cort::app::writeFile(embeddings_path,
                           [&](std::ostream& out) { cort::io::writeEmbeddings(out, scene.detections); });
    } else {
      // A stale file from an earlier run with embeddings would not match these detections.
      std::filesystem::remove(embeddings_path, error);
    }
    if (render != RenderMode::None)
      renderScene(directory, directory.filename().empty() ? "synthetic" : directory.filename().string(), render, fps,
                  sensor_noise, spec, classes, scene.ground_truth);
    cort::app::writeFile(directory / "gt.txt",
                         [&](std::ostream& out) { cort::io::writeKittiTracks(out, scene.ground_truth); });
    cort::app::writeFile(directory / "scene.txt", [&](std::ostream& out) {
      out << describeScene(spec, classes, scene, render_args, output);
    });
  } catch (const std::exception& error) {
    std::cerr << "cort-synth: " << error.what() << "\n";
    return kExitWriteError;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& error) {
    // Not expected (options are validated first); reported rather than terminating.
    std::cerr << "cort-synth: internal error: " << error.what() << "\n";
    return kExitWriteError;
  }
}
