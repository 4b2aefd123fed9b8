// cort-eval: scores tracker result files against ground truth with HOTA, CLEAR MOT and Identity
// metrics, computed as TrackEval computes them (see common/metrics), for the KITTI tracking and
// MOTChallenge 2D box benchmarks.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cort/app/common_options.hpp"
#include "cort/app/output_file.hpp"
#include "cort/app/run_main.hpp"
#include "cort/io/formats.hpp"
#include "cort/metrics/evaluation.hpp"
#include "cort/metrics/kitti_dataset.hpp"
#include "cort/metrics/mot_dataset.hpp"

namespace fs = std::filesystem;
using namespace cort::metrics;

namespace {

constexpr const char* kDescription = R"(cort-eval: HOTA, CLEAR MOT and Identity metrics, exactly as TrackEval computes them.

Scores every sequence of a tracker's result files against the ground truth, per class, then
combines the sequences (COMBINED) and the classes (class-averaged and detection-averaged).

--benchmark kitti  (TrackEval Kitti2DBox; classes car and pedestrian)
  --gt GT            GT/label_02/<seq>.txt (or GT/<seq>.txt), KITTI tracking labels, 0-based
                     frames, and GT/evaluate_tracking.seqmap.<split> ("seq empty start end"
                     rows; the 4th column is the number of frames)
  --tracker DIR      DIR/<seq>.txt (or DIR/data/<seq>.txt) in the same label_02 layout
  sequences          the seqmap's (--seqmap FILE, else GT/evaluate_tracking.seqmap.<--split>,
                     split "training" by default); --sequences picks some of them (their
                     lengths still come from the seqmap, or, with no seqmap at all, from the
                     last frame in the files)
  preprocessing      always on (TrackEval has no switch): DontCare regions, Van / Person
                     distractors, occlusion > 2 and truncation > 0 gt, tracker boxes <= 25 px

--benchmark mot  (TrackEval MotChallenge2DBox; class pedestrian)
  --gt GT            GT/<seq>/gt/gt.txt and GT/<seq>/seqinfo.ini (seqLength), 1-based frames
  --tracker DIR      DIR/<seq>.txt (or DIR/data/<seq>.txt): frame,id,x,y,w,h,conf,-1,-1,-1
  sequences          --sequences a,b, or --seqmap FILE (TrackEval seqmap: a header row, then one
                     name per row), else every GT/<seq>/ holding gt/gt.txt
  preprocessing      distractor removal (classes 2, 7, 8, 12; MOT20 also 6) unless
                     --no-preproc (TrackEval's DO_PREPROC=False); never for MOT15. Zero-marked
                     and non-pedestrian gt rows are removed either way (MOT15 gt has no classes).
                     --mot-benchmark auto picks MOT15 when the gt has no class column.

A missing tracker file is an error, as in TrackEval.

Output: a table per class (scores in percent), the JSON (--json) and CSV (--csv) hold every
TrackEval field per sequence, per class (COMBINED_SEQ) and over the classes (cls_comb_cls_av,
cls_comb_det_av), scores as fractions in [0, 1], HOTA fields also per alpha (0.05 .. 0.95).

Exit status: 0 on success (also --help, --version), 1 on bad input (missing files, bad rows:
the message names the file and line), 2 on bad command-line options.)";

// Bad command-line usage found after parsing: exit status 2.
using cort::app::UsageError;

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

void requireFile(const fs::path& path, const std::string& what) {
  if (!fs::is_regular_file(path)) {
    throw cort::io::ParseError(path.string(), 0, what + " not found");
  }
}

// DIR/<seq>.txt, or TrackEval's DIR/data/<seq>.txt.
std::string trackerFile(const fs::path& tracker_dir, const std::string& seq) {
  const fs::path direct = tracker_dir / (seq + ".txt");
  if (fs::is_regular_file(direct)) return direct.string();
  const fs::path sub = tracker_dir / "data" / (seq + ".txt");
  if (fs::is_regular_file(sub)) return sub.string();
  throw cort::io::ParseError(direct.string(), 0,
                             "tracker file for sequence " + seq + " not found (nor " + sub.string() + ")");
}

// 1 + the last frame number in a label_02 file (0 for an empty file).
std::int64_t kittiFramesInFile(const std::string& path) {
  std::int64_t frames = 0;
  for (const auto& row : cort::io::readKittiTracks(path)) frames = std::max(frames, row.frame + 1);
  return frames;
}

struct Options {
  std::string benchmark;
  std::string gt;
  std::string tracker;
  std::string seqmap;
  std::string split = "training";
  std::string sequences;
  std::string classes;
  std::string mot_benchmark = "auto";
  bool no_preproc = false;
  std::string json_path;
  std::string csv_path;
  bool quiet = false;
  int threads = 0;
};

void requireTrackerFolder(const Options& opt) {
  if (!fs::is_directory(opt.tracker)) throw cort::io::ParseError(opt.tracker, 0, "tracker folder not found");
}

std::vector<KittiSequenceFiles> kittiSequences(const Options& opt, std::vector<std::string>& notes) {
  const fs::path gt(opt.gt);
  if (!fs::is_directory(gt)) throw cort::io::ParseError(opt.gt, 0, "ground-truth folder not found");
  requireTrackerFolder(opt);
  const fs::path labels = fs::is_directory(gt / "label_02") ? gt / "label_02" : gt;
  const fs::path seqmap_path =
      opt.seqmap.empty() ? gt / ("evaluate_tracking.seqmap." + opt.split) : fs::path(opt.seqmap);
  const std::vector<std::string> wanted = splitList(opt.sequences);

  std::vector<SeqmapEntry> seqmap;
  if (fs::is_regular_file(seqmap_path)) {
    seqmap = readKittiSeqmap(seqmap_path.string());
  } else if (!opt.seqmap.empty() || wanted.empty()) {
    throw cort::io::ParseError(seqmap_path.string(), 0,
                               "seqmap not found (KITTI needs one for the sequence lengths; "
                               "--seqmap FILE or --split NAME)");
  }

  std::vector<KittiSequenceFiles> out;
  auto add = [&](const std::string& name, std::int64_t frames) {
    KittiSequenceFiles files;
    files.name = name;
    files.gt_file = (labels / (name + ".txt")).string();
    requireFile(files.gt_file, "ground-truth file for sequence " + name);
    files.tracker_file = trackerFile(opt.tracker, name);
    files.num_frames = frames;
    out.push_back(std::move(files));
  };
  if (wanted.empty()) {
    for (const SeqmapEntry& e : seqmap) add(e.name, e.num_frames);
  } else if (!seqmap.empty() || fs::is_regular_file(seqmap_path)) {
    for (const std::string& name : wanted) {
      const auto it = std::find_if(seqmap.begin(), seqmap.end(),
                                   [&](const SeqmapEntry& e) { return e.name == name; });
      if (it == seqmap.end()) {
        throw cort::io::ParseError(seqmap_path.string(), 0, "sequence " + name + " is not in the seqmap");
      }
      add(name, it->num_frames);
    }
  } else {
    notes.push_back("no seqmap (" + seqmap_path.string() +
                    "): sequence lengths taken from the last frame in the gt and tracker files");
    for (const std::string& name : wanted) {
      const std::string gt_file = (labels / (name + ".txt")).string();
      requireFile(gt_file, "ground-truth file for sequence " + name);
      const std::string tracker_file = trackerFile(opt.tracker, name);
      add(name, std::max(kittiFramesInFile(gt_file), kittiFramesInFile(tracker_file)));
    }
  }
  if (out.empty()) throw UsageError("no sequences to evaluate");
  return out;
}

std::vector<MotSequenceFiles> motSequences(const Options& opt) {
  const fs::path gt(opt.gt);
  if (!fs::is_directory(gt)) throw cort::io::ParseError(opt.gt, 0, "ground-truth folder not found");
  requireTrackerFolder(opt);
  std::vector<std::string> names = splitList(opt.sequences);
  if (names.empty() && !opt.seqmap.empty()) names = readMotSeqmap(opt.seqmap);
  if (names.empty() && opt.seqmap.empty()) {
    for (const auto& entry : fs::directory_iterator(gt)) {
      if (entry.is_directory() && fs::is_regular_file(entry.path() / "gt" / "gt.txt")) {
        names.push_back(entry.path().filename().string());
      }
    }
    std::sort(names.begin(), names.end());
  }
  if (names.empty()) throw UsageError("no sequences to evaluate (no " + opt.gt + "/<seq>/gt/gt.txt found)");
  std::vector<MotSequenceFiles> out;
  for (const std::string& name : names) {
    MotSequenceFiles files;
    files.name = name;
    files.gt_file = (gt / name / "gt" / "gt.txt").string();
    requireFile(files.gt_file, "ground-truth file for sequence " + name);
    const fs::path ini = gt / name / "seqinfo.ini";
    requireFile(ini, "seqinfo.ini for sequence " + name);
    files.num_frames = cort::io::readSeqInfo(ini.string()).length;
    files.tracker_file = trackerFile(opt.tracker, name);
    out.push_back(std::move(files));
  }
  return out;
}

// ---- output ------------------------------------------------------------------------------------

struct Column {
  const char* header;
  double (*value)(const MetricResults&);
  bool percent;
};

const std::vector<Column>& tableColumns() {
  static const std::vector<Column> columns = {
      {"HOTA", [](const MetricResults& m) { return alphaMean(m.hota.hota); }, true},
      {"DetA", [](const MetricResults& m) { return alphaMean(m.hota.det_a); }, true},
      {"AssA", [](const MetricResults& m) { return alphaMean(m.hota.ass_a); }, true},
      {"DetRe", [](const MetricResults& m) { return alphaMean(m.hota.det_re); }, true},
      {"DetPr", [](const MetricResults& m) { return alphaMean(m.hota.det_pr); }, true},
      {"AssRe", [](const MetricResults& m) { return alphaMean(m.hota.ass_re); }, true},
      {"AssPr", [](const MetricResults& m) { return alphaMean(m.hota.ass_pr); }, true},
      {"LocA", [](const MetricResults& m) { return alphaMean(m.hota.loc_a); }, true},
      {"MOTA", [](const MetricResults& m) { return m.clear.mota; }, true},
      {"MOTP", [](const MetricResults& m) { return m.clear.motp; }, true},
      {"IDF1", [](const MetricResults& m) { return m.identity.idf1; }, true},
      {"IDSW", [](const MetricResults& m) { return m.clear.idsw; }, false},
      {"FP", [](const MetricResults& m) { return m.clear.clr_fp; }, false},
      {"FN", [](const MetricResults& m) { return m.clear.clr_fn; }, false},
      {"MT", [](const MetricResults& m) { return m.clear.mt; }, false},
      {"PT", [](const MetricResults& m) { return m.clear.pt; }, false},
      {"ML", [](const MetricResults& m) { return m.clear.ml; }, false},
      {"Frag", [](const MetricResults& m) { return m.clear.frag; }, false},
      {"GT_IDs", [](const MetricResults& m) { return m.count.gt_ids; }, false},
      {"IDs", [](const MetricResults& m) { return m.count.ids; }, false},
  };
  return columns;
}

void printRow(const std::string& label, const MetricResults& m) {
  std::printf("%-22s", label.c_str());
  for (const Column& c : tableColumns()) {
    const double v = c.value(m);
    if (c.percent) {
      std::printf(" %7.3f", 100.0 * v);
    } else {
      std::printf(" %7.0f", v);
    }
  }
  std::printf("\n");
}

void printHeader(const std::string& title) {
  std::printf("\n%-22s", title.c_str());
  for (const Column& c : tableColumns()) std::printf(" %7s", c.header);
  std::printf("\n");
}

void printTables(const EvaluationResults& results) {
  for (const ClassResults& cls : results.classes) {
    printHeader(cls.class_name);
    for (const SequenceResults& s : cls.sequences) printRow(s.sequence, s.metrics);
    printRow("COMBINED", cls.combined);
  }
  if (results.classes.size() > 1) {
    printHeader("all classes");
    printRow("class-averaged", results.class_averaged);
    printRow("detection-averaged", results.det_averaged);
  }
}

nlohmann::ordered_json number(double v, bool is_count) {
  if (std::isnan(v)) return nullptr;
  if (is_count && std::isfinite(v)) return static_cast<std::int64_t>(std::llround(v));
  return v;
}

nlohmann::ordered_json toJson(const MetricResults& m) {
  nlohmann::ordered_json hota, per_alpha, clear, identity, count;
  for (const auto& [name, values] : m.hota.arrayFields()) {
    const bool is_count = std::string(name).rfind("HOTA_", 0) == 0;
    hota[name] = number(alphaMean(*values), false);
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const double v : *values) list.push_back(number(v, is_count));
    per_alpha[name] = list;
  }
  for (const NamedValue& f : m.hota.scalarFields()) hota[f.name] = number(f.value, f.is_count);
  hota["per_alpha"] = per_alpha;
  for (const NamedValue& f : m.clear.fields()) clear[f.name] = number(f.value, f.is_count);
  for (const NamedValue& f : m.identity.fields()) identity[f.name] = number(f.value, f.is_count);
  for (const NamedValue& f : m.count.fields()) count[f.name] = number(f.value, f.is_count);
  return {{"HOTA", hota}, {"CLEAR", clear}, {"Identity", identity}, {"Count", count}};
}

void writeJson(const std::string& path, const Options& opt, const EvaluationResults& results,
               const std::string& preprocessing, double elapsed_ms) {
  nlohmann::ordered_json j;
  j["benchmark"] = opt.benchmark;
  j["gt"] = opt.gt;
  j["tracker"] = opt.tracker;
  j["preprocessing"] = preprocessing;
  j["alphas"] = hotaAlphas();
  j["elapsed_ms"] = elapsed_ms;
  nlohmann::ordered_json classes;
  for (const ClassResults& cls : results.classes) {
    nlohmann::ordered_json seqs;
    for (const SequenceResults& s : cls.sequences) seqs[s.sequence] = toJson(s.metrics);
    classes[cls.class_name] = {{"sequences", seqs}, {"COMBINED_SEQ", toJson(cls.combined)}};
  }
  j["classes"] = classes;
  j["cls_comb_cls_av"] = toJson(results.class_averaged);
  j["cls_comb_det_av"] = toJson(results.det_averaged);
  cort::app::writeFile(path, [&](std::ostream& out) { out << j.dump(2) << "\n"; });
}

std::string csvNumber(double v, bool is_count) {
  if (std::isnan(v)) return "nan";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, is_count ? "%.0f" : "%.17g", v);
  return buffer;
}

// TrackEval's detailed CSV columns (float fields, integer fields, then every array field per
// alpha as NAME___<int(100 * alpha)> and its mean as NAME___AUC), with class and seq first.
void writeCsvRows(std::ostream& out, const EvaluationResults& results) {
  const MetricResults empty;
  std::vector<std::string> header = {"class", "seq"};
  for (const NamedValue& f : empty.hota.scalarFields()) header.push_back(f.name);
  for (const NamedValue& f : empty.clear.fields()) header.push_back(f.name);
  for (const NamedValue& f : empty.identity.fields()) header.push_back(f.name);
  for (const NamedValue& f : empty.count.fields()) header.push_back(f.name);
  for (const auto& [name, values] : empty.hota.arrayFields()) {
    (void)values;
    for (const double alpha : hotaAlphas()) {
      header.push_back(std::string(name) + "___" + std::to_string(static_cast<int>(100 * alpha)));
    }
    header.push_back(std::string(name) + "___AUC");
  }
  for (std::size_t i = 0; i < header.size(); ++i) out << (i ? "," : "") << header[i];
  out << "\n";
  auto row = [&](const std::string& cls, const std::string& seq, const MetricResults& m) {
    out << cls << "," << seq;
    for (const NamedValue& f : m.hota.scalarFields()) out << "," << csvNumber(f.value, f.is_count);
    for (const NamedValue& f : m.clear.fields()) out << "," << csvNumber(f.value, f.is_count);
    for (const NamedValue& f : m.identity.fields()) out << "," << csvNumber(f.value, f.is_count);
    for (const NamedValue& f : m.count.fields()) out << "," << csvNumber(f.value, f.is_count);
    for (const auto& [name, values] : m.hota.arrayFields()) {
      const bool is_count = std::string(name).rfind("HOTA_", 0) == 0;
      for (const double v : *values) out << "," << csvNumber(v, is_count);
      out << "," << csvNumber(alphaMean(*values), false);
    }
    out << "\n";
  };
  for (const ClassResults& cls : results.classes) {
    for (const SequenceResults& s : cls.sequences) row(cls.class_name, s.sequence, s.metrics);
    row(cls.class_name, "COMBINED", cls.combined);
  }
  row("cls_comb_cls_av", "COMBINED", results.class_averaged);
  row("cls_comb_det_av", "COMBINED", results.det_averaged);
}

void writeCsv(const std::string& path, const EvaluationResults& results) {
  cort::app::writeFile(path, [&](std::ostream& out) { writeCsvRows(out, results); });
}

int run(const Options& opt) {
  std::vector<std::string> notes;
  EvaluationResults results;
  std::string preprocessing;
  double elapsed_ms = 0.0;
  std::size_t num_classes = 0;
  using Clock = std::chrono::steady_clock;

  if (opt.benchmark == "kitti") {
    if (opt.no_preproc) {
      throw UsageError("--no-preproc applies to --benchmark mot only (TrackEval's Kitti2DBox always preprocesses)");
    }
    if (opt.mot_benchmark != "auto") throw UsageError("--mot-benchmark applies to --benchmark mot only");
    std::vector<KittiClass> classes;
    for (const std::string& name : splitList(opt.classes.empty() ? "car,pedestrian" : opt.classes)) {
      const auto cls = parseKittiClass(name);
      if (!cls) throw UsageError("unknown KITTI class '" + name + "' (valid: car, pedestrian)");
      if (std::find(classes.begin(), classes.end(), *cls) == classes.end()) classes.push_back(*cls);
    }
    if (classes.empty()) throw UsageError("--classes is empty");
    const std::vector<KittiSequenceFiles> sequences = kittiSequences(opt, notes);
    const auto start = Clock::now();
    results = evaluateKitti(sequences, classes, opt.threads);
    elapsed_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    preprocessing = "Kitti2DBox";
    num_classes = classes.size();
  } else {
    if (opt.split != "training") throw UsageError("--split applies to --benchmark kitti only");
    for (const std::string& name : splitList(opt.classes)) {
      if (name != "pedestrian") {
        throw UsageError("unknown MOTChallenge class '" + name + "' (valid: pedestrian)");
      }
    }
    const auto benchmark = parseMotBenchmark(opt.mot_benchmark);
    if (!benchmark) throw UsageError("unknown --mot-benchmark '" + opt.mot_benchmark + "'");
    MotOptions mot;
    mot.do_preproc = !opt.no_preproc;
    mot.benchmark = *benchmark;
    const std::vector<MotSequenceFiles> sequences = motSequences(opt);
    const auto start = Clock::now();
    results = evaluateMot(sequences, mot, opt.threads);
    elapsed_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    preprocessing = mot.do_preproc ? "DO_PREPROC=True" : "DO_PREPROC=False";
    preprocessing += ", benchmark " + std::string(motBenchmarkName(mot.benchmark));
    num_classes = 1;
  }

  for (const std::string& note : notes) std::cerr << "cort-eval: note: " << note << "\n";
  if (!opt.quiet) printTables(results);
  std::printf("%sscored %zu sequence%s (%zu class%s) in %.1f ms\n", opt.quiet ? "" : "\n",
              results.num_sequences, results.num_sequences == 1 ? "" : "s", num_classes,
              num_classes == 1 ? "" : "es", elapsed_ms);
  if (!opt.json_path.empty()) writeJson(opt.json_path, opt, results, preprocessing, elapsed_ms);
  if (!opt.csv_path.empty()) writeCsv(opt.csv_path, results);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "cort-eval"};
  app.get_formatter()->column_width(30);
  cort::app::addVersionFlag(app);
  Options opt;
  app.add_option("--benchmark", opt.benchmark, "kitti or mot")
      ->required()
      ->check(CLI::IsMember({"kitti", "mot"}));
  app.add_option("--gt", opt.gt, "Ground-truth folder (layouts above)")->required();
  app.add_option("--tracker", opt.tracker, "Folder of tracker result files <seq>.txt")->required();
  auto* seqmap = app.add_option("--seqmap", opt.seqmap, "Sequence list (KITTI seqmap or TrackEval MOT seqmap)");
  auto* sequences = app.add_option("--sequences", opt.sequences, "Only these sequences (comma list)");
  if (seqmap && sequences) seqmap->excludes(sequences);
  app.add_option("--split", opt.split, "KITTI: seqmap GT/evaluate_tracking.seqmap.SPLIT")->capture_default_str();
  app.add_option("--classes", opt.classes, "KITTI: car,pedestrian (default both); MOT: pedestrian");
  app.add_flag("--no-preproc", opt.no_preproc, "MOT: TrackEval's DO_PREPROC=False (no distractor removal)");
  app.add_option("--mot-benchmark", opt.mot_benchmark, "MOT: auto, MOT15, MOT16, MOT17 or MOT20")
      ->capture_default_str();
  app.add_option("--json", opt.json_path, "Write every field to this JSON file");
  app.add_option("--csv", opt.csv_path, "Write every field to this CSV file (TrackEval's detailed columns)");
  app.add_option("-j,--threads", opt.threads, "Sequences scored in parallel; 0 = one thread per core")
      ->capture_default_str()
      ->check(CLI::Range(0, 256));
  app.add_flag("-q,--quiet", opt.quiet, "Print only the timing line");

  return cort::app::runMain(app, argc, argv, [&] {
    if (!opt.seqmap.empty() && !opt.sequences.empty()) throw UsageError("--seqmap and --sequences exclude each other");
    return run(opt);
  });
}
