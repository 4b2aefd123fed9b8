#include "cort/config/tracker_config_yaml.hpp"

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace cort::config {

namespace {

// Reads one mapping, checking that every key it holds is one we know.
class Section {
 public:
  Section(const YAML::Node& node, std::string path, const std::string& source)
      : node_(node), path_(std::move(path)), source_(source) {
    if (!node_.IsMap()) fail(node_, (path_.empty() ? "the configuration" : "'" + path_ + "'") + " must be a mapping");
  }

  [[noreturn]] void fail(const YAML::Node& at, const std::string& message) const {
    const int line = at.Mark().line >= 0 ? at.Mark().line + 1 : 0;
    throw ConfigError(source_ + (line > 0 ? ":" + std::to_string(line) : "") + ": " + message);
  }

  std::string key(const std::string& name) const { return path_.empty() ? name : path_ + "." + name; }

  // Visits the known keys; any other key is an error listing the known ones.
  void visit(const std::map<std::string, std::function<void(const YAML::Node&)>>& handlers) const {
    for (const auto& entry : node_) {
      const auto name = entry.first.as<std::string>();
      const auto it = handlers.find(name);
      if (it == handlers.end()) {
        std::string known;
        for (const auto& h : handlers) known += (known.empty() ? "" : ", ") + h.first;
        fail(entry.first, "unknown key '" + key(name) + "' (known: " + known + ")");
      }
      try {
        it->second(entry.second);
      } catch (const YAML::Exception&) {
        fail(entry.second, "'" + key(name) + "' has the wrong type");
      }
    }
  }

  double number(const YAML::Node& n, const std::string& name) const {
    if (!n.IsScalar()) fail(n, "'" + key(name) + "' must be a number");
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, "'" + key(name) + "' must be a number, got '" + n.Scalar() + "'");
    }
    if (!std::isfinite(v)) fail(n, "'" + key(name) + "' must be finite");
    return v;
  }

  int integer(const YAML::Node& n, const std::string& name) const {
    if (!n.IsScalar()) fail(n, "'" + key(name) + "' must be an integer");
    try {
      return n.as<int>();
    } catch (const YAML::Exception&) {
      fail(n, "'" + key(name) + "' must be an integer, got '" + n.Scalar() + "'");
    }
  }

  bool boolean(const YAML::Node& n, const std::string& name) const {
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(n, "'" + key(name) + "' must be true or false");
    }
  }

  std::string text(const YAML::Node& n, const std::string& name) const {
    if (!n.IsScalar()) fail(n, "'" + key(name) + "' must be a string");
    return n.Scalar();
  }

  std::vector<std::string> texts(const YAML::Node& n, const std::string& name) const {
    if (!n.IsSequence()) fail(n, "'" + key(name) + "' must be a list");
    std::vector<std::string> out;
    for (const auto& item : n) out.push_back(text(item, name));
    return out;
  }

  template <typename T>
  T choice(const YAML::Node& n, const std::string& name,
           const std::vector<std::pair<std::string, T>>& options) const {
    const std::string v = text(n, name);
    std::string known;
    for (const auto& [label, value] : options) {
      if (label == v) return value;
      known += (known.empty() ? "" : ", ") + label;
    }
    fail(n, "'" + key(name) + "' is '" + v + "'; expected one of " + known);
  }

  const std::string& source() const { return source_; }
  const std::string& path() const { return path_; }

 private:
  YAML::Node node_;
  std::string path_;
  const std::string& source_;
};

const std::vector<std::pair<std::string, BoxMetric>> kMetrics = {
    {"iou", BoxMetric::Iou}, {"giou", BoxMetric::Giou}, {"diou", BoxMetric::Diou}, {"ciou", BoxMetric::Ciou}};
const std::vector<std::pair<std::string, AssignmentKind>> kAlgorithms = {
    {"jonker-volgenant", AssignmentKind::JonkerVolgenant}, {"hungarian", AssignmentKind::Hungarian}};
const std::vector<std::pair<std::string, TrackerMode>> kModes = {
    {"cort", TrackerMode::Cort}, {"monolithic", TrackerMode::Monolithic}, {"iou-only", TrackerMode::IouOnly}};
const std::vector<std::pair<std::string, ReportedBox>> kBoxes = {
    {"filtered", ReportedBox::Filtered}, {"detection", ReportedBox::Detection}};

template <typename T>
std::string label(const std::vector<std::pair<std::string, T>>& options, T value) {
  for (const auto& [l, v] : options) {
    if (v == value) return l;
  }
  return "?";
}

void readGroups(const Section& top, const YAML::Node& n, CortConfig& c) {
  c.tracker.groups.clear();
  c.tracker.monolithic_groups = false;
  if (n.IsScalar()) {
    const std::string spec = n.Scalar();
    if (spec == "per-class") return;
    if (spec == "all") {
      c.tracker.monolithic_groups = true;
      return;
    }
    try {
      c.tracker.groups = ClassGroups::parseSpecs(spec);
    } catch (const std::invalid_argument& e) {
      top.fail(n, std::string("'groups': ") + e.what());
    }
    return;
  }
  if (!n.IsSequence()) top.fail(n, "'groups' must be per-class, all, a 'a+b,c' string or a list");
  for (const auto& item : n) {
    Section g(item, "groups[]", top.source());
    ClassGroupSpec spec;
    g.visit({{"name", [&](const YAML::Node& v) { spec.name = g.text(v, "name"); }},
             {"classes", [&](const YAML::Node& v) { spec.classes = g.texts(v, "classes"); }}});
    c.tracker.groups.push_back(std::move(spec));
  }
}


CortConfig fromNode(const YAML::Node& root, const std::string& source);

// Sets root[a][b]... = value for "a.b=value", creating mappings on the way.
void applyOverride(YAML::Node& root, const std::string& override_text) {
  const auto fail = [&](const std::string& why) { throw ConfigError("--set " + override_text + ": " + why); };
  const auto eq = override_text.find('=');
  if (eq == std::string::npos || eq == 0) fail("expected KEY=VALUE, e.g. track.out_patience=20");
  const std::string path = override_text.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(override_text.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    fail("the value is not valid YAML (" + e.msg + ")");
  }
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  std::vector<std::string> keys;
  for (std::size_t start = 0;;) {
    const auto dot = path.find('.', start);
    keys.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (keys.back().empty()) fail("empty key in '" + path + "'");
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  // yaml-cpp nodes are handles: walking with a copy and assigning through it edits `root`.
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    YAML::Node next = chain.back()[keys[i]];
    if (next.IsDefined() && !next.IsMap()) fail("'" + keys[i] + "' is not a section");
    if (!next.IsDefined()) chain.back()[keys[i]] = YAML::Node(YAML::NodeType::Map);
    chain.push_back(chain.back()[keys[i]]);
  }
  chain.back()[keys.back()] = value;
}

}  // namespace

CortConfig parseConfig(const std::string& yaml, const std::string& source,
                       const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(source + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  for (const auto& o : overrides) {
    applyOverride(root, o);
    try {
      (void)fromNode(root, source);
    } catch (const ConfigError& e) {
      throw ConfigError("--set " + o + ": " + e.what());
    }
  }
  return fromNode(root, source);
}

namespace {

CortConfig fromNode(const YAML::Node& root, const std::string& source) {
  CortConfig c;
  if (root.IsNull()) return c;  // an empty file is the defaults
  Section top(root, "", source);
  TrackerConfig& t = c.tracker;
  top.visit({
      {"classes", [&](const YAML::Node& n) { t.classes = top.texts(n, "classes"); }},
      {"groups", [&](const YAML::Node& n) { readGroups(top, n, c); }},
      {"mode", [&](const YAML::Node& n) { c.mode = top.choice(n, "mode", kModes); }},
      {"threads", [&](const YAML::Node& n) { t.threads = top.integer(n, "threads"); }},
      {"parallel_min_pairs", [&](const YAML::Node& n) { t.parallel_min_pairs = top.integer(n, "parallel_min_pairs"); }},
      {"detection", [&](const YAML::Node& n) {
         Section s(n, "detection", source);
         s.visit({{"min_score", [&](const YAML::Node& v) { t.min_score = s.number(v, "min_score"); }}});
       }},
      {"track", [&](const YAML::Node& n) {
         Section s(n, "track", source);
         s.visit({{"in_patience", [&](const YAML::Node& v) { t.lifecycle.in_patience = s.integer(v, "in_patience"); }},
                  {"out_patience", [&](const YAML::Node& v) { t.lifecycle.out_patience = s.integer(v, "out_patience"); }},
                  {"init_score", [&](const YAML::Node& v) { t.init_score = s.number(v, "init_score"); }}});
       }},
      {"stage1", [&](const YAML::Node& n) {
         Section s(n, "stage1", source);
         s.visit({{"metric", [&](const YAML::Node& v) { t.stage1.metric = s.choice(v, "metric", kMetrics); }},
                  {"max_cost", [&](const YAML::Node& v) { t.stage1.max_cost = s.number(v, "max_cost"); }}});
       }},
      {"stage2", [&](const YAML::Node& n) {
         Section s(n, "stage2", source);
         s.visit({{"enabled", [&](const YAML::Node& v) { t.stage2.enabled = s.boolean(v, "enabled"); }},
                  {"history", [&](const YAML::Node& v) { t.stage2.history = s.integer(v, "history"); }},
                  {"max_cost", [&](const YAML::Node& v) { t.stage2.max_cost = s.number(v, "max_cost"); }}});
       }},
      {"recovery", [&](const YAML::Node& n) {
         Section s(n, "recovery", source);
         s.visit({{"enabled", [&](const YAML::Node& v) { t.recovery.enabled = s.boolean(v, "enabled"); }},
                  {"min_score", [&](const YAML::Node& v) { t.recovery.min_score = s.number(v, "min_score"); }},
                  {"max_cost", [&](const YAML::Node& v) { t.recovery.max_cost = s.number(v, "max_cost"); }}});
       }},
      {"motion", [&](const YAML::Node& n) {
         Section s(n, "motion", source);
         s.visit({{"reupdate_after_misses", [&](const YAML::Node& v) { t.reupdate_after_misses = s.boolean(v, "reupdate_after_misses"); }},
                  {"std_position", [&](const YAML::Node& v) { t.motion.std_position = s.number(v, "std_position"); }},
                  {"std_velocity", [&](const YAML::Node& v) { t.motion.std_velocity = s.number(v, "std_velocity"); }},
                  {"std_measurement", [&](const YAML::Node& v) { t.motion.std_measurement = s.number(v, "std_measurement"); }}});
       }},
      {"assignment", [&](const YAML::Node& n) {
         Section s(n, "assignment", source);
         s.visit({{"algorithm", [&](const YAML::Node& v) { t.assignment.algorithm = s.choice(v, "algorithm", kAlgorithms); }},
                  {"dummy_margin", [&](const YAML::Node& v) { t.assignment.dummy_margin = s.number(v, "dummy_margin"); }}});
       }},
      {"offline", [&](const YAML::Node& n) {
         Section s(n, "offline", source);
         s.visit({{"backfill_tentative", [&](const YAML::Node& v) { t.offline.backfill_tentative = s.boolean(v, "backfill_tentative"); }},
                  {"max_interpolation_gap", [&](const YAML::Node& v) { t.offline.max_interpolation_gap = s.integer(v, "max_interpolation_gap"); }},
                  {"min_track_hits", [&](const YAML::Node& v) { t.offline.min_track_hits = s.integer(v, "min_track_hits"); }}});
       }},
      {"output", [&](const YAML::Node& n) {
         Section s(n, "output", source);
         s.visit({{"box", [&](const YAML::Node& v) { t.output.box = s.choice(v, "box", kBoxes); }},
                  {"tentative", [&](const YAML::Node& v) { t.output.tentative = s.boolean(v, "tentative"); }},
                  {"dead_reckoned", [&](const YAML::Node& v) { t.output.dead_reckoned = s.boolean(v, "dead_reckoned"); }}});
       }},
  });
  try {
    validate(t);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(source + ": " + e.what());
  }
  return c;
}

}  // namespace

CortConfig loadConfig(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open configuration file");
  std::ostringstream text;
  text << in.rdbuf();
  return parseConfig(text.str(), path, overrides);
}

std::string toYaml(const CortConfig& c) {
  const TrackerConfig& t = c.tracker;
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "classes" << YAML::Value << YAML::Flow << t.classes;
  out << YAML::Key << "groups" << YAML::Value;
  if (t.monolithic_groups) {
    out << "all";
  } else if (t.groups.empty()) {
    out << "per-class";
  } else {
    out << YAML::BeginSeq;
    for (const auto& g : t.groups) {
      out << YAML::BeginMap;
      if (!g.name.empty()) out << YAML::Key << "name" << YAML::Value << g.name;
      out << YAML::Key << "classes" << YAML::Value << YAML::Flow << g.classes << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }
  out << YAML::Key << "mode" << YAML::Value << label(kModes, c.mode);
  out << YAML::Key << "threads" << YAML::Value << t.threads;
  out << YAML::Key << "parallel_min_pairs" << YAML::Value << t.parallel_min_pairs;
  out << YAML::Key << "detection" << YAML::Value << YAML::BeginMap << YAML::Key << "min_score"
      << YAML::Value << t.min_score << YAML::EndMap;
  out << YAML::Key << "track" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "in_patience" << YAML::Value << t.lifecycle.in_patience;
  out << YAML::Key << "out_patience" << YAML::Value << t.lifecycle.out_patience;
  out << YAML::Key << "init_score" << YAML::Value << t.init_score << YAML::EndMap;
  out << YAML::Key << "stage1" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "metric" << YAML::Value << label(kMetrics, t.stage1.metric);
  out << YAML::Key << "max_cost" << YAML::Value << t.stage1.max_cost << YAML::EndMap;
  out << YAML::Key << "stage2" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "enabled" << YAML::Value << t.stage2.enabled;
  out << YAML::Key << "history" << YAML::Value << t.stage2.history;
  out << YAML::Key << "max_cost" << YAML::Value << t.stage2.max_cost << YAML::EndMap;
  out << YAML::Key << "recovery" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "enabled" << YAML::Value << t.recovery.enabled;
  out << YAML::Key << "min_score" << YAML::Value << t.recovery.min_score;
  out << YAML::Key << "max_cost" << YAML::Value << t.recovery.max_cost << YAML::EndMap;
  out << YAML::Key << "motion" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "reupdate_after_misses" << YAML::Value << t.reupdate_after_misses;
  out << YAML::Key << "std_position" << YAML::Value << t.motion.std_position;
  out << YAML::Key << "std_velocity" << YAML::Value << t.motion.std_velocity;
  out << YAML::Key << "std_measurement" << YAML::Value << t.motion.std_measurement << YAML::EndMap;
  out << YAML::Key << "assignment" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "algorithm" << YAML::Value << label(kAlgorithms, t.assignment.algorithm);
  out << YAML::Key << "dummy_margin" << YAML::Value << t.assignment.dummy_margin << YAML::EndMap;
  out << YAML::Key << "output" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "box" << YAML::Value << label(kBoxes, t.output.box);
  out << YAML::Key << "tentative" << YAML::Value << t.output.tentative;
  out << YAML::Key << "dead_reckoned" << YAML::Value << t.output.dead_reckoned << YAML::EndMap;
  out << YAML::Key << "offline" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "backfill_tentative" << YAML::Value << t.offline.backfill_tentative;
  out << YAML::Key << "max_interpolation_gap" << YAML::Value << t.offline.max_interpolation_gap;
  out << YAML::Key << "min_track_hits" << YAML::Value << t.offline.min_track_hits << YAML::EndMap;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace cort::config
