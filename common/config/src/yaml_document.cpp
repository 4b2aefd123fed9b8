// The shared strict-YAML glue (yaml_document.hpp).

#include "yaml_document.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include <yaml-cpp/eventhandler.h>

namespace cort::config {

namespace {

// Fails on a key given twice in one mapping, at any depth: yaml-cpp keeps both entries, and the
// reader would silently take the last (or merge two `stage1:` sections). Keys are compared as
// written; a non-scalar key is the reader's to refuse.
void requireUniqueKeys(const YAML::Node& n, const std::string& source) {
  if (n.IsSequence()) {
    for (const auto& item : n) requireUniqueKeys(item, source);
    return;
  }
  if (!n.IsMap()) return;
  std::vector<std::pair<std::string, YAML::Mark>> seen;
  for (const auto& entry : n) {
    if (entry.first.IsScalar()) {
      const std::string& name = entry.first.Scalar();
      for (const auto& [other, mark] : seen) {
        if (other != name) continue;
        throw ConfigError(positionPrefix(source, entry.first.Mark()) + "duplicate key '" + name + "'" +
                          (mark.line >= 0 ? " (first at line " + std::to_string(mark.line + 1) + ")" : ""));
      }
      seen.emplace_back(name, entry.first.Mark());
    }
    requireUniqueKeys(entry.second, source);
  }
}

// Where each document of `yaml` starts ("---" or its first line): only the positions are kept.
class DocumentStarts : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> marks;
  void OnDocumentStart(const YAML::Mark& mark) override { marks.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

// The one YAML document of `yaml` (a null node for an empty text), with no key given twice.
// Throws ConfigError "SOURCE:LINE: message" for a syntax error, a duplicate key, or a second
// document: a file holding two (`---`) would otherwise be read as its first alone.
YAML::Node loadOneDocumentImpl(const std::string& yaml, const std::string& source) {
  YAML::Node document;
  std::optional<YAML::Mark> second;
  try {
    document = YAML::Load(yaml);
    // The documents are counted by a parser asked for two at most: yaml-cpp's LoadAll never
    // ends on some malformed texts (it keeps returning empty documents; found by config_fuzz).
    std::istringstream in(yaml);
    YAML::Parser parser(in);
    DocumentStarts starts;
    if (parser.HandleNextDocument(starts) && parser.HandleNextDocument(starts)) {
      second = starts.marks.size() > 1 ? starts.marks[1] : YAML::Mark();
    }
  } catch (const YAML::ParserException& e) {
    throw ConfigError(positionPrefix(source, e.mark) + e.msg);
  }
  if (second) throw ConfigError(positionPrefix(source, *second) + "a second YAML document; a configuration is one document");
  requireUniqueKeys(document, source);
  return document;
}

// A copy of `n` that has no positions: an error in a --set value must not point at a line of the
// file it is applied to.
YAML::Node withoutMarks(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Scalar: {
      YAML::Node copy(n.Scalar());
      copy.SetTag(n.Tag());
      return copy;
    }
    case YAML::NodeType::Sequence: {
      YAML::Node copy(YAML::NodeType::Sequence);
      for (const auto& item : n) copy.push_back(withoutMarks(item));
      return copy;
    }
    case YAML::NodeType::Map: {
      YAML::Node copy(YAML::NodeType::Map);
      for (const auto& entry : n) copy[withoutMarks(entry.first)] = withoutMarks(entry.second);
      return copy;
    }
    default:
      return YAML::Node(YAML::NodeType::Null);
  }
}

}  // namespace

std::string positionPrefix(const std::string& source, const YAML::Mark& mark) {
  if (source.empty()) return "";
  return source + (mark.line >= 0 ? ":" + std::to_string(mark.line + 1) : "") + ": ";
}

void failAt(const std::string& source, const YAML::Mark& mark, const std::string& message) {
  const int line = mark.line >= 0 ? mark.line + 1 : 0;
  if (source.empty()) throw ConfigError(message);
  throw ConfigError(source + (line > 0 ? ":" + std::to_string(line) : "") + ": " + message);
}

std::string joinedNames(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

std::string readConfigFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open configuration file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

YAML::Node loadOneDocument(const std::string& yaml, const std::string& source) {
  return loadOneDocumentImpl(yaml, source);
}

// Sets root[a][b]... = value for "a.b=value", creating mappings on the way.
void applyOverride(YAML::Node& root, const std::string& override_text, const std::string& source,
                   const OverridePrepare& prepare) {
  const auto fail = [&](const std::string& why) { throw ConfigError("--set " + override_text + ": " + why); };
  const auto eq = override_text.find('=');
  if (eq == std::string::npos || eq == 0) fail("expected KEY=VALUE, e.g. track.out_patience=20");
  const std::string path = override_text.substr(0, eq);
  YAML::Node value;
  try {
    value = withoutMarks(loadOneDocument(override_text.substr(eq + 1), "value"));
  } catch (const ConfigError& e) {
    fail(std::string("the value is not valid YAML (") + e.what() + ")");
  }
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  // A file that is a scalar or a list: yaml-cpp's operator[] below would throw its own exception.
  if (!root.IsMap()) failAt(source, root.Mark(), "the configuration must be a mapping");
  std::vector<std::string> keys;
  for (std::size_t start = 0;;) {
    const auto end = path.find('.', start);
    keys.push_back(path.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (keys.back().empty()) fail("empty key in '" + path + "'");
    if (end == std::string::npos) break;
    start = end + 1;
  }
  if (prepare) {
    try {
      prepare(root, keys);
    } catch (const ConfigError& e) {
      fail(e.what());
    }
  }
  // yaml-cpp nodes are handles: walking with a copy and assigning through it edits `root`.
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    YAML::Node next = chain.back()[keys[i]];
    if (next.IsDefined() && !next.IsNull() && !next.IsMap()) fail("'" + keys[i] + "' is not a section");
    if (!next.IsDefined() || next.IsNull()) chain.back()[keys[i]] = YAML::Node(YAML::NodeType::Map);
    chain.push_back(chain.back()[keys[i]]);
  }
  chain.back()[keys.back()] = value;
}


ConfigValue readScalarValue(const YAML::Node& n, const ConfigKey& key, const std::string& shown,
                            const std::string& source) {
  const auto fail = [&](const std::string& message) { failAt(source, n.Mark(), message); };
  ConfigValue v;
  switch (key.type) {
    case ConfigType::Boolean: {
      bool b = false;
      if (!n.IsScalar() || !YAML::convert<bool>::decode(n, b)) fail("'" + shown + "' must be true or false");
      v = b;
      break;
    }
    case ConfigType::Integer: {
      if (!n.IsScalar()) fail("'" + shown + "' must be an integer");
      int i = 0;
      if (!YAML::convert<int>::decode(n, i)) fail("'" + shown + "' must be an integer, got '" + n.Scalar() + "'");
      v = i;
      break;
    }
    case ConfigType::Number: {
      if (!n.IsScalar()) fail("'" + shown + "' must be a number");
      double d = 0.0;
      if (!YAML::convert<double>::decode(n, d)) fail("'" + shown + "' must be a number, got '" + n.Scalar() + "'");
      if (!std::isfinite(d)) fail("'" + shown + "' must be finite");
      v = d;
      break;
    }
    case ConfigType::Choice: {
      if (!n.IsScalar()) fail("'" + shown + "' must be a string");
      const std::string name = n.Scalar();
      if (std::find(key.choices.begin(), key.choices.end(), name) == key.choices.end())
        fail("'" + shown + "' is '" + name + "'; expected one of " + joinedNames(key.choices));
      v = name;
      break;
    }
    default:
      fail("'" + shown + "' cannot be read here");
  }
  if (!key.inRange(v)) fail(shown + " must be " + key.rangeText());
  return v;
}

}  // namespace cort::config
