#include "cort/config/config_reference.hpp"

#include "cort/config/tracker_config_yaml.hpp"
#include "cort/tracker/config_keys.hpp"
#include "reference_parts.hpp"

namespace cort::config {

namespace {

constexpr const char* kBegin = "<!-- BEGIN cort-config reference";
constexpr const char* kEnd = "<!-- END cort-config reference -->";

std::string replaceAll(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

std::string row(const ConfigKey& key) {
  return "| `" + key.name() + "` | " + keyTypeText(key) + " | `" + key.defaultText() + "` | " +
         (key.per_group ? "yes" : "") + " | " + markdownCell(key.doc) + " |\n";
}

}  // namespace

std::string keyTypeText(const ConfigKey& key) {
  std::string range = key.type == ConfigType::Number && key.rangeText() == "finite" ? "" : key.rangeText();
  range = replaceAll(replaceAll(range, ">=", "≥"), "<=", "≤");
  switch (key.type) {
    case ConfigType::Boolean:
      return "bool";
    case ConfigType::Integer:
      return range.empty() ? "int" : "int " + range;
    case ConfigType::Number:
      return range.empty() ? "number" : "number " + range;
    case ConfigType::Choice: {
      std::string out;
      for (const auto& c : key.choices) out += (out.empty() ? "`" : ", `") + c + "`";
      return out;
    }
    case ConfigType::Names:
      return "list of names";
    case ConfigType::Groups:
      return "`per-class`, `all`, `\"A+B,C\"`, a list or a mapping";
  }
  return "?";
}

std::string markdownCell(const std::string& text) { return replaceAll(text, "|", "\\|"); }

std::string keyReferenceMarkdown() {
  std::string out = "## Keys\n";
  for (const ConfigSection& section : configSections()) {
    out += "\n### " + (section.name.empty() ? std::string("Top level") : "`" + section.name + "`");
    if (!section.title.empty()) out += " (" + section.title + ")";
    out += "\n\n";
    if (!section.intro.empty()) out += section.intro + "\n\n";
    out += "| key | type | default | per group | meaning |\n|---|---|---|---|---|\n";
    for (const ConfigKey& key : configKeys()) {
      if (key.section() == section.name) out += row(key);
    }
    if (!section.notes.empty()) out += "\n" + section.notes + "\n";
  }
  return out;
}

std::string withKeyReference(const std::string& readme) {
  const auto begin = readme.find(kBegin);
  const auto begin_end = begin == std::string::npos ? begin : readme.find("-->", begin);
  const auto end = readme.find(kEnd);
  if (begin == std::string::npos || begin_end == std::string::npos || end == std::string::npos || end < begin_end) {
    throw ConfigError(std::string("no key reference markers (\"") + kBegin + " ... -->\" and \"" + kEnd + "\")");
  }
  const std::size_t body = readme.find('\n', begin_end);
  if (body == std::string::npos || body > end) throw ConfigError("the key reference's begin marker must end its line");
  return readme.substr(0, body + 1) + keyReferenceMarkdown() + "\n" + readme.substr(end);
}

}  // namespace cort::config
