// Port of trackeval/datasets/mot_challenge_2d_box.py (class MotChallenge2DBox):
// _load_raw_file and get_preprocessed_seq_data.

#include "cort/metrics/mot_dataset.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>
#include <utility>

#include "cort/io/formats.hpp"
#include "cort/metrics/box_similarity.hpp"
#include "parallel_map.hpp"
#include "row_lines.hpp"
#include "scipy_lsa.hpp"

namespace cort::metrics {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();  // np.finfo('float').eps
constexpr int kPedestrian = 1;  // class_name_to_class_id['pedestrian']
// distractor_class_names = ['person_on_vehicle', 'static_person', 'distractor', 'reflection']
constexpr int kDistractorClasses[] = {2, 7, 8, 12};
constexpr int kNonMotVehicle = 6;  // a distractor for MOT20 only
constexpr double kMatchThreshold = 0.5;

std::string lowercase(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

[[noreturn]] void failRow(const std::string& path, std::size_t row_index, const std::string& message) {
  throw io::ParseError(path, detail::physicalLineOfRow(path, row_index), message);
}

std::vector<std::vector<MotObject>> loadFile(const std::string& path, std::int64_t num_frames,
                                             bool is_gt, bool* has_classes) {
  const std::vector<io::TrackedBox> rows = io::readMotTracks(path);
  std::vector<std::vector<MotObject>> frames(static_cast<std::size_t>(num_frames));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const io::TrackedBox& row = rows[r];
    if (row.frame > num_frames) {
      failRow(path, r,
              "frame " + std::to_string(row.frame) + " is outside the sequence, which has " +
                  std::to_string(num_frames) + " frames (1.." + std::to_string(num_frames) +
                  ", seqLength in seqinfo.ini)");
    }
    if (!is_gt && row.mot_class > kPedestrian) {
      failRow(path, r,
              "class " + std::to_string(row.mot_class) +
                  ": evaluation is only valid for the pedestrian class (1), as in TrackEval");
    }
    MotObject object;
    object.id = row.id;
    object.mot_class = row.mot_class;
    // gt_extras['zero_marked'] = int(column 7); the row is kept when that is != 0, i.e. when
    // the value is at least 1 in magnitude (int() truncates toward zero).
    object.zero_marked = !(std::fabs(row.score) >= 1.0);
    object.box = row.box;
    if (has_classes && row.mot_class != -1) *has_classes = true;
    frames[static_cast<std::size_t>(row.frame - 1)].push_back(object);
  }
  return frames;
}

std::vector<std::int64_t> idsOf(const std::vector<MotObject>& objects) {
  std::vector<std::int64_t> ids;
  ids.reserve(objects.size());
  for (const MotObject& o : objects) ids.push_back(o.id);
  return ids;
}

std::vector<Box> boxesOf(const std::vector<MotObject>& objects) {
  std::vector<Box> boxes;
  boxes.reserve(objects.size());
  for (const MotObject& o : objects) boxes.push_back(o.box);
  return boxes;
}

}  // namespace

std::string_view motBenchmarkName(MotBenchmark benchmark) {
  switch (benchmark) {
    case MotBenchmark::Auto: return "auto";
    case MotBenchmark::MOT15: return "MOT15";
    case MotBenchmark::MOT16: return "MOT16";
    case MotBenchmark::MOT17: return "MOT17";
    case MotBenchmark::MOT20: return "MOT20";
  }
  return "auto";
}

std::optional<MotBenchmark> parseMotBenchmark(std::string_view name) {
  const std::string lower = lowercase(name);
  for (const MotBenchmark b : {MotBenchmark::Auto, MotBenchmark::MOT15, MotBenchmark::MOT16,
                               MotBenchmark::MOT17, MotBenchmark::MOT20}) {
    if (lower == lowercase(motBenchmarkName(b))) return b;
  }
  return std::nullopt;
}

std::vector<std::string> readMotSeqmap(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io::ParseError(path, 0, "cannot open seqmap file");
  std::vector<std::string> names;
  std::string line;
  std::size_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (line_number == 1) continue;  // `if i == 0 ...: continue`: the header row
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::string name = line.substr(0, line.find(','));
    while (!name.empty() && std::isspace(static_cast<unsigned char>(name.back()))) name.pop_back();
    std::size_t begin = 0;
    while (begin < name.size() && std::isspace(static_cast<unsigned char>(name[begin]))) ++begin;
    name.erase(0, begin);
    if (name.empty()) continue;  // `row[0] == ''`
    if (std::find(names.begin(), names.end(), name) != names.end()) {
      throw io::ParseError(path, line_number, "sequence '" + name + "' is listed twice");
    }
    names.push_back(std::move(name));
  }
  if (in.bad()) throw io::ParseError(path, 0, "read error");
  return names;
}

MotRawSequence loadMotSequence(const MotSequenceFiles& files) {
  if (files.num_frames < 0 || files.num_frames > io::kMaxFrames) {
    throw io::ParseError(files.gt_file, 0,
                         "sequence " + files.name + ": invalid length " + std::to_string(files.num_frames));
  }
  MotRawSequence raw;
  raw.name = files.name;
  raw.gt = loadFile(files.gt_file, files.num_frames, /*is_gt=*/true, &raw.gt_has_classes);
  raw.tracker = loadFile(files.tracker_file, files.num_frames, /*is_gt=*/false, nullptr);
  // get_preprocessed_seq_data starts with _check_unique_ids(raw_data), before any filtering.
  for (std::size_t t = 0; t < raw.gt.size(); ++t) {
    const std::int64_t frame = static_cast<std::int64_t>(t) + 1;
    checkUniqueIds(idsOf(raw.tracker[t]), raw.name, frame, "Tracker");
    checkUniqueIds(idsOf(raw.gt[t]), raw.name, frame, "Ground-truth");
  }
  return raw;
}

MotBenchmark resolveMotBenchmark(const MotRawSequence& raw, MotBenchmark requested) {
  if (requested != MotBenchmark::Auto) return requested;
  return raw.gt_has_classes ? MotBenchmark::MOT17 : MotBenchmark::MOT15;
}

EvalSequence preprocessMot(const MotRawSequence& raw, const MotOptions& options) {
  const MotBenchmark benchmark = resolveMotBenchmark(raw, options.benchmark);
  const bool is_mot15 = benchmark == MotBenchmark::MOT15;
  auto is_distractor = [&](int mot_class) {
    if (benchmark == MotBenchmark::MOT20 && mot_class == kNonMotVehicle) return true;
    return std::find(std::begin(kDistractorClasses), std::end(kDistractorClasses), mot_class) !=
           std::end(kDistractorClasses);
  };

  JonkerVolgenantAssignment solver;
  CostMatrix matching_cost;
  std::vector<FileIdFrame> frames(raw.gt.size());
  std::vector<char> removed;
  for (std::size_t t = 0; t < raw.gt.size(); ++t) {
    const std::vector<MotObject>& gt = raw.gt[t];
    const std::vector<MotObject>& tracker = raw.tracker[t];
    // _calculate_similarities: IoU of every gt (all classes) with every tracker det.
    const Eigen::MatrixXd similarity = boxIou(boxesOf(gt), boxesOf(tracker));

    // Distractor matching: only with DO_PREPROC, and never for MOT15.
    removed.assign(tracker.size(), 0);
    if (options.do_preproc && !is_mot15 && !gt.empty() && !tracker.empty()) {
      matching_cost.resize(similarity.rows(), similarity.cols());
      for (Eigen::Index i = 0; i < similarity.rows(); ++i) {
        for (Eigen::Index j = 0; j < similarity.cols(); ++j) {
          const double s = similarity(i, j);
          matching_cost(i, j) = -(s < kMatchThreshold - kEps ? 0.0 : s);
        }
      }
      for (const auto& [r, c] : detail::linearSumAssignment(solver, matching_cost)) {
        if (!(-matching_cost(r, c) > 0 + kEps)) continue;
        if (is_distractor(gt[static_cast<std::size_t>(r)].mot_class)) removed[static_cast<std::size_t>(c)] = 1;
      }
    }

    // gt_to_keep_mask = (zero_marked != 0) & (class == pedestrian), the class part not for MOT15;
    // applied whether or not DO_PREPROC is set.
    std::vector<Eigen::Index> kept_rows, kept_cols;
    FileIdFrame& out = frames[t];
    for (std::size_t i = 0; i < gt.size(); ++i) {
      if (gt[i].zero_marked) continue;
      if (!is_mot15 && gt[i].mot_class != kPedestrian) continue;
      kept_rows.push_back(static_cast<Eigen::Index>(i));
      out.gt_ids.push_back(gt[i].id);
    }
    for (std::size_t j = 0; j < tracker.size(); ++j) {
      if (removed[j]) continue;
      kept_cols.push_back(static_cast<Eigen::Index>(j));
      out.tracker_ids.push_back(tracker[j].id);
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
  return relabelIds(raw.name, std::move(frames), 1);
}

EvaluationResults evaluateMot(const std::vector<MotSequenceFiles>& sequences, const MotOptions& options,
                              int threads) {
  const auto per_sequence = detail::parallelMap<MetricResults>(
      sequences.size(), threads, [&](std::size_t s) {
        return evaluateSequence(preprocessMot(loadMotSequence(sequences[s]), options));
      });
  EvaluationResults results;
  ClassResults cls{"pedestrian", {}, {}};
  for (std::size_t s = 0; s < sequences.size(); ++s) {
    cls.sequences.push_back(SequenceResults{sequences[s].name, per_sequence[s]});
  }
  results.classes.push_back(std::move(cls));
  combineResults(results);
  return results;
}

}  // namespace cort::metrics
