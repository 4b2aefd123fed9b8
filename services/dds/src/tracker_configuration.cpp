#include "cort/dds/tracker_configuration.hpp"

#include <unistd.h>

#include <sstream>
#include <stdexcept>
#include <vector>

#include "cort/dds/convert.hpp"
#include "cort/dds/message_keys.hpp"
#include "cort/dds/qos.hpp"
#include "cort/tracker/class_groups.hpp"
#include "cort/tracker/class_names.hpp"

namespace cort::dds {

config::CortConfig pipelineConfig(const TrackerConfig& tracker, TrackerMode mode) {
  config::CortConfig c;
  c.tracker = tracker;
  c.mode = mode;
  const TrackerConfig defaults;
  c.tracker.threads = defaults.threads;
  c.tracker.parallel_min_pairs = defaults.parallel_min_pairs;
  return c;
}

std::string hostName() {
  char name[256] = {};
  if (::gethostname(name, sizeof(name) - 1) != 0) return "unknown";
  return name;
}

std::string processId() { return hostName() + ":" + std::to_string(::getpid()); }

msg::TrackerConfiguration toConfigurationMessage(const config::CortConfig& config, const std::string& tracker) {
  checkProcessKey(tracker, "tracker");
  msg::TrackerConfiguration m;
  m.tracker(tracker);
  m.yaml(config::toYaml(config));
  m.fingerprint(config::configFingerprint(config));
  m.class_names(config.tracker.classes);
  const ClassNames classes(config.tracker.classes);
  const ClassGroups groups = makeClassGroups(config.tracker, classes);
  std::vector<std::string> names;
  for (const ClassGroup& g : groups.groups()) names.push_back(g.name);
  m.groups(std::move(names));
  m.output_tentative(config.tracker.output.tentative);
  m.output_dead_reckoned(config.tracker.output.dead_reckoned);
  return m;
}

namespace {

// Why `names` are not a table of names (at most kMaxClassNames, each a nameProblem() name and not
// empty), or "".
std::string namesProblem(const char* field, const std::vector<std::string>& names) {
  if (names.size() > kMaxClassNames)
    return std::string(field) + " has " + std::to_string(names.size()) + " elements, more than the limit of " +
           std::to_string(kMaxClassNames);
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string at = std::string(field) + "[" + std::to_string(i) + "] ";
    if (names[i].empty()) return at + "is empty";
    if (std::string problem = nameProblem(names[i]); !problem.empty()) return at + problem;
  }
  return {};
}

}  // namespace

void validate(const msg::TrackerConfiguration& message) {
  const auto& id = message.tracker();
  const std::string id_problem = processKeyProblem(std::string_view(id.c_str(), id.size()));
  if (!id_problem.empty())
    throw std::invalid_argument(std::string(topic::kTrackerConfig) + ": tracker '" + printable(id.c_str()) + "' " +
                                id_problem);
  const std::string where = std::string(topic::kTrackerConfig) + " of tracker '" + id.to_string() + "': ";
  if (message.yaml().size() > kMaxConfigurationYaml)
    throw std::invalid_argument(where + "yaml is " + std::to_string(message.yaml().size()) +
                                " bytes, longer than the limit of " + std::to_string(kMaxConfigurationYaml));
  for (const auto& [field, names] : {std::pair<const char*, const std::vector<std::string>*>{"class_names", &message.class_names()},
                                     {"groups", &message.groups()}}) {
    const std::string problem = namesProblem(field, *names);
    if (!problem.empty()) throw std::invalid_argument(where + problem);
  }
}

AdoptedConfiguration fromConfigurationMessage(const msg::TrackerConfiguration& message) {
  validate(message);
  const std::string where = std::string(topic::kTrackerConfig) + " of tracker '" + message.tracker().to_string() + "'";
  AdoptedConfiguration a;
  a.tracker_id = message.tracker().to_string();
  try {
    a.config = config::parseConfig(message.yaml(), where);
  } catch (const config::ConfigError& e) {
    throw std::invalid_argument(e.what());
  }
  a.fingerprint = config::configFingerprint(a.config);
  if (a.fingerprint != message.fingerprint())
    throw std::invalid_argument(where + ": fingerprint " + config::formatFingerprint(message.fingerprint()) +
                                " is not its yaml's (" + config::formatFingerprint(a.fingerprint) + ")");
  if (message.class_names() != a.config.tracker.classes)
    throw std::invalid_argument(where + ": class_names differ from its yaml's classes");
  a.tracker = a.config.tracker;
  applyMode(a.tracker, a.config.mode);
  try {
    validate(a.tracker);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + ": " + e.what());
  }
  return a;
}

namespace {

struct YamlLine {
  std::size_t indent = 0;
  std::string key, value;  // value empty for a "key:" line that opens a map
};

YamlLine parseLine(const std::string& line) {
  YamlLine l;
  while (l.indent < line.size() && line[l.indent] == ' ') ++l.indent;
  const std::string content = line.substr(l.indent);
  const auto colon = content.find(": ");
  if (colon != std::string::npos) {
    l.key = content.substr(0, colon);
    l.value = content.substr(colon + 2);
  } else if (!content.empty() && content.back() == ':') {
    l.key = content.substr(0, content.size() - 1);
  } else {
    l.key = content;  // not a mapping line (toYaml writes none): shown whole
  }
  return l;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

}  // namespace

ConfigDifference firstDifference(const std::string& first_yaml, const std::string& second_yaml) {
  const std::vector<std::string> a = lines(first_yaml), b = lines(second_yaml);
  // The open maps above the current line: (indent, key). Equal lines keep both texts' paths equal.
  std::vector<std::pair<std::size_t, std::string>> path;
  const auto dotted = [&path](const YamlLine& l) {
    while (!path.empty() && path.back().first >= l.indent) path.pop_back();
    std::string key;
    for (const auto& p : path) key += p.second + ".";
    return key + l.key;
  };
  for (std::size_t i = 0; i < a.size() || i < b.size(); ++i) {
    const bool has_a = i < a.size(), has_b = i < b.size();
    if (has_a && has_b && a[i] == b[i]) {
      const YamlLine l = parseLine(a[i]);
      dotted(l);
      if (l.value.empty()) path.emplace_back(l.indent, l.key);
      continue;
    }
    ConfigDifference d;
    const YamlLine la = has_a ? parseLine(a[i]) : YamlLine{}, lb = has_b ? parseLine(b[i]) : YamlLine{};
    const auto show = [](const YamlLine& l) { return l.value.empty() ? "(a section)" : l.value; };
    if (has_a && has_b && la.key == lb.key && la.indent == lb.indent) {
      d.key = dotted(la);
      d.first = show(la);
      d.second = show(lb);
    } else {
      // Different keys here: one side has a key (e.g. a group's parameter) the other lacks.
      const YamlLine& first = has_a ? la : lb;
      d.key = dotted(first);
      d.first = has_a ? show(la) : "(absent)";
      d.second = has_b && lb.key == la.key ? show(lb) : "(absent)";
    }
    return d;
  }
  return {};
}

std::string ConfigDifference::describe(const std::string& first_name, const std::string& second_name) const {
  if (key.empty()) return "";
  return key + ": " + first + " (" + first_name + ") vs " + second + " (" + second_name + ")";
}

}  // namespace cort::dds
