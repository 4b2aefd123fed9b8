// The key reference (markdown) and JSON schema of a key-table configuration (option_table.hpp),
// in the form and vocabulary of the tracker's (config_reference.cpp, config_schema.cpp).

#include <nlohmann/json.hpp>

#include "cort/config/option_table.hpp"
#include "cort/config/tracker_config_yaml.hpp"
#include "reference_parts.hpp"

namespace cort::config {

namespace {

using Json = nlohmann::ordered_json;

std::string valueText(const OptionKey& key, const OptionValue& v) {
  return std::visit(
      [&](const auto& x) -> std::string {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, std::vector<double>>) {
          std::string out;
          for (const double d : x)
            out += (out.empty() ? "" : ", ") + (key.rule.type == ConfigType::Integer
                                                    ? std::to_string(static_cast<long long>(d))
                                                    : formatConfigValue(d));
          return "[" + out + "]";
        } else if constexpr (std::is_same_v<T, std::map<std::string, std::string>> ||
                             std::is_same_v<T, std::map<std::string, int>>) {
          std::string out;
          for (const auto& [from, to] : x) {
            if constexpr (std::is_same_v<T, std::map<std::string, int>>) out += (out.empty() ? "" : ", ") + from + ": " + std::to_string(to);
            else out += (out.empty() ? "" : ", ") + from + ": " + to;
          }
          return "{" + out + "}";
        } else if constexpr (std::is_same_v<T, std::string>) {
          return x.empty() ? "\"\"" : x;
        } else {
          return formatConfigValue(ConfigValue(x));
        }
      },
      v);
}

std::string typeText(const OptionKey& key) {
  switch (key.kind) {
    case OptionKind::Scalar:
      return keyTypeText(key.rule);
    case OptionKind::Text:
      return "text";
    case OptionKind::Numbers:
      return "list of " + std::to_string(key.count) + " " + keyTypeText(key.rule);
    case OptionKind::NameMap:
      return "mapping of names to names";
    case OptionKind::Counts:
      return "mapping of names to " + keyTypeText(key.rule);
  }
  return "?";
}

Json toJson(const OptionValue& v) {
  return std::visit([](const auto& x) { return Json(x); }, v);
}

Json valueSchema(const OptionKey& key) {
  Json s;
  switch (key.kind) {
    case OptionKind::Scalar:
      s = keyTypeSchema(key.rule);
      break;
    case OptionKind::Text:
      s["type"] = "string";
      break;
    case OptionKind::Numbers:
      s = {{"type", "array"}, {"items", keyTypeSchema(key.rule)}, {"minItems", key.count}, {"maxItems", key.count}};
      break;
    case OptionKind::NameMap:
      s = {{"type", "object"}, {"additionalProperties", {{"type", "string"}, {"minLength", 1}}}};
      break;
    case OptionKind::Counts:
      s = {{"type", "object"}, {"additionalProperties", keyTypeSchema(key.rule)}};
      break;
  }
  s["default"] = toJson(key.default_value);
  s["description"] = key.rule.doc;
  return s;
}

}  // namespace

std::string optionsReferenceMarkdown(const OptionTable& table) {
  std::string out;
  for (const ConfigSection& section : table.sections) {
    out += "\n#### " + (section.name.empty() ? std::string("Top level") : "`" + section.name + "`");
    if (!section.title.empty()) out += " (" + section.title + ")";
    out += "\n\n";
    if (!section.intro.empty()) out += section.intro + "\n\n";
    out += "| key | type | default | meaning |\n|---|---|---|---|\n";
    for (const OptionKey& key : table.keys) {
      if (key.rule.section() != section.name) continue;
      out += "| `" + key.rule.name() + "` | " + markdownCell(typeText(key)) + " | `" +
             markdownCell(valueText(key, key.default_value)) + "` | " + markdownCell(key.rule.doc) + " |\n";
    }
    if (!section.notes.empty()) out += "\n" + section.notes + "\n";
  }
  return out;
}

std::string withOptionsReference(const OptionTable& table, const std::string& readme) {
  const std::string begin_marker = "<!-- BEGIN " + table.program + " reference";
  const std::string end_marker = "<!-- END " + table.program + " reference -->";
  const auto begin = readme.find(begin_marker);
  const auto begin_end = begin == std::string::npos ? begin : readme.find("-->", begin);
  const auto end = readme.find(end_marker);
  if (begin == std::string::npos || begin_end == std::string::npos || end == std::string::npos || end < begin_end)
    throw ConfigError("no key reference markers (\"" + begin_marker + " ... -->\" and \"" + end_marker + "\")");
  const std::size_t body = readme.find('\n', begin_end);
  if (body == std::string::npos || body > end) throw ConfigError("the key reference's begin marker must end its line");
  return readme.substr(0, body + 1) + optionsReferenceMarkdown(table) + "\n" + readme.substr(end);
}

std::string optionsSchemaJson(const OptionTable& table) {
  Json schema;
  schema["$schema"] = "https://json-schema.org/draft/2020-12/schema";
  schema["title"] = table.title;
  schema["description"] = "A " + table.program + " configuration file. Generated by `cort-config schema " +
                          table.program + "` from the key table in " + table.table_source +
                          ": edit the table, not this file. deploy/config/README.md documents every key.";
  schema["type"] = "object";
  schema["additionalProperties"] = false;
  Json properties = Json::object();
  for (const ConfigSection& section : table.sections) {
    Json keys = Json::object();
    for (const OptionKey& key : table.keys) {
      if (key.rule.section() != section.name) continue;
      if (section.name.empty()) properties[key.rule.path] = valueSchema(key);
      else keys[key.rule.name()] = valueSchema(key);
    }
    if (!section.name.empty())
      properties[section.name] = {{"type", "object"}, {"additionalProperties", false}, {"properties", keys}};
  }
  schema["properties"] = properties;
  return schema.dump(2) + "\n";
}

}  // namespace cort::config
