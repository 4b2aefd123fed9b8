// Port of trackeval/datasets/kitti_2d_box.py (class Kitti2DBox): _load_raw_file and
// get_preprocessed_seq_data, with _BaseDataset._load_simple_text_file's row filtering.

#include "cort/metrics/kitti_dataset.hpp"

#include <cctype>
#include <charconv>
#include <fstream>
#include <limits>
#include <set>
#include <utility>

#include "cort/io/formats.hpp"
#include "cort/metrics/box_similarity.hpp"
#include "parallel_map.hpp"
#include "row_lines.hpp"
#include "scipy_lsa.hpp"

namespace cort::metrics {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();  // np.finfo('float').eps

// Kitti2DBox's class_name_to_class_id.
constexpr int kCar = 1;
constexpr int kVan = 2;
constexpr int kPedestrian = 4;
constexpr int kPerson = 5;  // "person sitting"
struct ClassEntry {
  const char* name;
  int id;
};
constexpr ClassEntry kClassNameToClassId[] = {
    {"car", 1},     {"van", 2},  {"truck", 3}, {"pedestrian", 4}, {"person", 5},
    {"cyclist", 6}, {"tram", 7}, {"misc", 8},  {"dontcare", 9},   {"car_2", 1}};

// Kitti2DBox's thresholds.
constexpr int kMaxOcclusion = 2;
constexpr int kMaxTruncation = 0;
constexpr double kMinHeight = 25.0;
constexpr double kMatchThreshold = 0.5;       // preprocessing matches need IoU >= 0.5
constexpr double kCrowdIgnoreFraction = 0.5;  // removed when more than this is inside DontCare

std::string lowercase(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::optional<int> classIdOf(std::string_view type) {
  const std::string lower = lowercase(type);
  for (const ClassEntry& e : kClassNameToClassId) {
    if (lower == e.name) return e.id;
  }
  return std::nullopt;
}

[[noreturn]] void failRow(const std::string& path, std::size_t row_index, const std::string& message) {
  throw io::ParseError(path, detail::physicalLineOfRow(path, row_index), message);
}

// Rows of one file, split by timestep, after _load_simple_text_file's filters.
void loadFile(const std::string& path, std::int64_t num_frames, bool is_gt,
              std::vector<std::vector<KittiObject>>& objects,
              std::vector<std::vector<Box>>* crowd_ignore_regions) {
  const std::vector<io::TrackedBox> rows = io::readKittiTracks(path);
  objects.assign(static_cast<std::size_t>(num_frames), {});
  if (crowd_ignore_regions) crowd_ignore_regions->assign(static_cast<std::size_t>(num_frames), {});
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const io::TrackedBox& row = rows[r];
    if (row.frame >= num_frames) {
      failRow(path, r,
              "frame " + std::to_string(row.frame) + " is outside the sequence, which has " +
                  std::to_string(num_frames) + " frames (0.." + std::to_string(num_frames - 1) +
                  ", from the seqmap)");
    }
    const std::size_t t = static_cast<std::size_t>(row.frame);
    // crowd_ignore_filter {2: ['dontcare']} for gt only, checked before anything else.
    if (is_gt && lowercase(row.type) == "dontcare") {
      crowd_ignore_regions->at(t).push_back(row.box);
      continue;
    }
    // remove_negative_ids=True, checked before the class conversion.
    if (row.id < 0) continue;
    const std::optional<int> class_id = classIdOf(row.type);
    if (!class_id) {
      failRow(path, r,
              "unknown KITTI type '" + row.type +
                  "' (TrackEval's Kitti2DBox knows Car, Van, Truck, Pedestrian, Person, Cyclist, "
                  "Tram, Misc, DontCare)");
    }
    KittiObject object;
    object.id = row.id;
    object.class_id = *class_id;
    object.box = row.box;
    object.truncation = row.truncated;
    object.occlusion = row.occluded;
    objects[t].push_back(object);
  }
}

std::vector<std::string_view> splitSeqmapFields(std::string_view line) {
  std::vector<std::string_view> fields;
  const bool commas = line.find(',') != std::string_view::npos;
  std::size_t i = 0;
  while (i <= line.size()) {
    auto is_separator = [&](char c) {
      return commas ? c == ',' : (c == ' ' || c == '\t');
    };
    std::size_t end = i;
    while (end < line.size() && !is_separator(line[end])) ++end;
    std::string_view field = line.substr(i, end - i);
    while (!field.empty() && (field.front() == ' ' || field.front() == '\t')) field.remove_prefix(1);
    while (!field.empty() && (field.back() == ' ' || field.back() == '\t')) field.remove_suffix(1);
    if (commas || !field.empty()) fields.push_back(field);
    if (end >= line.size()) break;
    i = end + 1;
  }
  return fields;
}

}  // namespace

std::string_view kittiClassName(KittiClass cls) {
  return cls == KittiClass::Car ? "car" : "pedestrian";
}

std::optional<KittiClass> parseKittiClass(std::string_view name) {
  const std::string lower = lowercase(name);
  if (lower == "car") return KittiClass::Car;
  if (lower == "pedestrian") return KittiClass::Pedestrian;
  return std::nullopt;
}

std::vector<SeqmapEntry> readKittiSeqmap(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io::ParseError(path, 0, "cannot open seqmap file");
  std::vector<SeqmapEntry> entries;
  std::set<std::string> seen;
  std::string line;
  std::size_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
    const std::vector<std::string_view> fields = splitSeqmapFields(line);
    if (fields.empty() || (fields.size() == 1 && fields[0].empty())) continue;
    if (fields.size() < 4) {
      throw io::ParseError(path, line_number,
                           "expected 'name empty start end', found " + std::to_string(fields.size()) +
                               " field(s)");
    }
    std::int64_t length = 0;
    const std::string_view text = fields[3];
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), length);
    if (error != std::errc() || end != text.data() + text.size() || length < 0 ||
        length > io::kMaxFrames) {
      throw io::ParseError(path, line_number,
                           "column 4 (number of frames): '" + std::string(text) +
                               "' is not a frame count in 0.." + std::to_string(io::kMaxFrames));
    }
    SeqmapEntry entry{std::string(fields[0]), length};
    if (entry.name.empty()) throw io::ParseError(path, line_number, "empty sequence name");
    if (!seen.insert(entry.name).second) {
      throw io::ParseError(path, line_number, "sequence '" + entry.name + "' is listed twice");
    }
    entries.push_back(std::move(entry));
  }
  if (in.bad()) throw io::ParseError(path, 0, "read error");
  return entries;
}

KittiRawSequence loadKittiSequence(const KittiSequenceFiles& files) {
  if (files.num_frames < 0 || files.num_frames > io::kMaxFrames) {
    throw io::ParseError(files.gt_file, 0,
                         "sequence " + files.name + ": invalid length " + std::to_string(files.num_frames));
  }
  KittiRawSequence raw;
  raw.name = files.name;
  loadFile(files.gt_file, files.num_frames, /*is_gt=*/true, raw.gt, &raw.crowd_ignore_regions);
  loadFile(files.tracker_file, files.num_frames, /*is_gt=*/false, raw.tracker, nullptr);
  return raw;
}

EvalSequence preprocessKitti(const KittiRawSequence& raw, KittiClass cls) {
  const int cls_id = cls == KittiClass::Car ? kCar : kPedestrian;
  const int distractor_class = cls == KittiClass::Car ? kVan : kPerson;

  JonkerVolgenantAssignment solver;
  CostMatrix matching_cost;
  std::vector<FileIdFrame> frames(raw.gt.size());
  std::vector<const KittiObject*> gt, tracker;
  std::vector<Box> gt_boxes, tracker_boxes, unmatched_boxes;
  std::vector<char> removed, matched;
  for (std::size_t t = 0; t < raw.gt.size(); ++t) {
    // 1) Only this class's dets, plus the distractor class's gt, take part.
    gt.clear();
    gt_boxes.clear();
    for (const KittiObject& o : raw.gt[t]) {
      if (o.class_id == cls_id || o.class_id == distractor_class) {
        gt.push_back(&o);
        gt_boxes.push_back(o.box);
      }
    }
    tracker.clear();
    tracker_boxes.clear();
    for (const KittiObject& o : raw.tracker[t]) {
      if (o.class_id == cls_id) {
        tracker.push_back(&o);
        tracker_boxes.push_back(o.box);
      }
    }
    const Eigen::MatrixXd similarity = boxIou(gt_boxes, tracker_boxes);

    // 2) Match tracker dets to these gt (IoU >= 0.5 - eps) and remove those matched to a
    //    distractor, occluded (> 2) or truncated (> 0) gt.
    removed.assign(tracker.size(), 0);
    matched.assign(tracker.size(), 0);
    if (!gt.empty() && !tracker.empty()) {
      matching_cost.resize(similarity.rows(), similarity.cols());
      for (Eigen::Index i = 0; i < similarity.rows(); ++i) {
        for (Eigen::Index j = 0; j < similarity.cols(); ++j) {
          const double s = similarity(i, j);
          matching_cost(i, j) = -(s < kMatchThreshold - kEps ? 0.0 : s);
        }
      }
      for (const auto& [r, c] : detail::linearSumAssignment(solver, matching_cost)) {
        if (!(-matching_cost(r, c) > 0 + kEps)) continue;  // actually_matched_mask
        matched[static_cast<std::size_t>(c)] = 1;
        const KittiObject& g = *gt[static_cast<std::size_t>(r)];
        const bool is_distractor_class = g.class_id == distractor_class;
        const bool is_occluded_or_truncated =
            g.occlusion > kMaxOcclusion + kEps || g.truncation > kMaxTruncation + kEps;
        if (is_distractor_class || is_occluded_or_truncated) removed[static_cast<std::size_t>(c)] = 1;
      }
    }

    // 3) Unmatched tracker dets: removed when height <= 25 + eps, or when more than half of
    //    their area (IoA) lies in one DontCare region.
    const std::vector<Box>& ignore_regions = raw.crowd_ignore_regions[t];
    for (std::size_t j = 0; j < tracker.size(); ++j) {
      if (matched[j]) continue;
      const Box& b = tracker[j]->box;
      const double height = b.y2 - b.y1;
      bool remove = height <= kMinHeight + kEps;
      for (std::size_t k = 0; k < ignore_regions.size() && !remove; ++k) {
        remove = boxIoa(b, ignore_regions[k]) > kCrowdIgnoreFraction + kEps;
      }
      if (remove) removed[j] = 1;
    }

    // 4) Keep only gt of the class that is neither occluded nor truncated beyond the limits.
    std::vector<Eigen::Index> kept_rows, kept_cols;
    FileIdFrame& out = frames[t];
    for (std::size_t i = 0; i < gt.size(); ++i) {
      const KittiObject& g = *gt[i];
      if (g.occlusion <= kMaxOcclusion && g.truncation <= kMaxTruncation && g.class_id == cls_id) {
        kept_rows.push_back(static_cast<Eigen::Index>(i));
        out.gt_ids.push_back(g.id);
      }
    }
    for (std::size_t j = 0; j < tracker.size(); ++j) {
      if (removed[j]) continue;
      kept_cols.push_back(static_cast<Eigen::Index>(j));
      out.tracker_ids.push_back(tracker[j]->id);
    }
    out.similarity.resize(static_cast<Eigen::Index>(kept_rows.size()),
                          static_cast<Eigen::Index>(kept_cols.size()));
    for (std::size_t i = 0; i < kept_rows.size(); ++i) {
      for (std::size_t j = 0; j < kept_cols.size(); ++j) {
        out.similarity(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
            similarity(kept_rows[i], kept_cols[j]);
      }
    }
  }
  // Frame numbers in messages are the file's (0-based) numbers.
  return relabelIds(raw.name, std::move(frames), 0);
}

EvaluationResults evaluateKitti(const std::vector<KittiSequenceFiles>& sequences,
                                const std::vector<KittiClass>& classes, int threads) {
  // Kitti2DBox.get_raw_seq_data once per sequence, then per class preprocessing and every
  // metric (trackeval/eval.py, eval_sequence).
  const auto per_sequence = detail::parallelMap<std::vector<MetricResults>>(
      sequences.size(), threads, [&](std::size_t s) {
        const KittiRawSequence raw = loadKittiSequence(sequences[s]);
        std::vector<MetricResults> per_class;
        for (const KittiClass cls : classes) per_class.push_back(evaluateSequence(preprocessKitti(raw, cls)));
        return per_class;
      });
  EvaluationResults results;
  for (std::size_t c = 0; c < classes.size(); ++c) {
    ClassResults cls{std::string(kittiClassName(classes[c])), {}, {}};
    for (std::size_t s = 0; s < sequences.size(); ++s) {
      cls.sequences.push_back(SequenceResults{sequences[s].name, per_sequence[s][c]});
    }
    results.classes.push_back(std::move(cls));
  }
  combineResults(results);
  return results;
}

}  // namespace cort::metrics
