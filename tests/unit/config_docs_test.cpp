// The documentation the key table generates: the committed key reference and JSON schema must be
// what the table makes today, the schema must be well-formed JSON, and the shipped presets must
// satisfy it (checked with the few JSON Schema keywords config_schema.cpp uses).

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>

#include "cort/config/config_reference.hpp"
#include "cort/config/option_table.hpp"
#include "cort/config/presets.hpp"
#include "cort/config/service_option_tables.hpp"
#include "cort/config/tracker_config_yaml.hpp"
#include "cort/tracker/config_keys.hpp"

namespace cort::config {
namespace {

using Json = nlohmann::json;
const std::filesystem::path kConfigDir = std::filesystem::path(CORT_SOURCE_DIR) / "deploy" / "config";

std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(ConfigDocs, ReadmeKeyReferenceIsWhatTheTableGenerates) {
  const std::string readme = readFile(kConfigDir / "README.md");
  ASSERT_FALSE(readme.empty());
  EXPECT_TRUE(withKeyReference(readme) == readme)
      << "deploy/config/README.md's key reference differs from the key table; regenerate it with\n"
         "  build/tools/cort-config/cort-config reference --update deploy/config/README.md";
  for (const ConfigKey& k : configKeys()) {
    EXPECT_NE(readme.find("| `" + k.name() + "` |"), std::string::npos) << k.path;
  }
  EXPECT_THROW(withKeyReference("no markers"), ConfigError);
}

TEST(ConfigDocs, SchemaFileIsWhatTheTableGenerates) {
  EXPECT_TRUE(readFile(kConfigDir / "cort-config.schema.json") == configSchemaJson())
      << "deploy/config/cort-config.schema.json differs from the key table; regenerate it with\n"
         "  build/tools/cort-config/cort-config schema > deploy/config/cort-config.schema.json";
}

TEST(ConfigDocs, SchemaIsWellFormedAndHasEveryKey) {
  const Json schema = Json::parse(configSchemaJson());  // throws when malformed
  EXPECT_EQ(schema.at("$schema"), "https://json-schema.org/draft/2020-12/schema");
  EXPECT_EQ(schema.at("additionalProperties"), false);
  for (const ConfigKey& k : configKeys()) {
    const Json& at = k.section().empty() ? schema.at("properties").at(k.path)
                                         : schema.at("$defs").at(k.section()).at("properties").at(k.name());
    EXPECT_EQ(at.at("description"), k.doc) << k.path;
    if (k.hasField()) {
      EXPECT_EQ(at.at("default"), std::visit([](const auto& v) { return Json(v); }, k.get(TrackerConfig{}))) << k.path;
    } else {
      EXPECT_TRUE(at.contains("default")) << k.path;
    }
  }
}

// --- a check of the schema vocabulary config_schema.cpp uses --------------------------------

// YAML's core schema: plain scalars that look like booleans or numbers are those.
Json toJson(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null:
      return nullptr;
    case YAML::NodeType::Sequence: {
      Json out = Json::array();
      for (const auto& item : n) out.push_back(toJson(item));
      return out;
    }
    case YAML::NodeType::Map: {
      Json out = Json::object();
      for (const auto& entry : n) out[entry.first.Scalar()] = toJson(entry.second);
      return out;
    }
    default:
      break;
  }
  const std::string s = n.Scalar();
  if (n.Tag() == "!") return s;  // quoted
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  if (std::regex_match(s, std::regex("[-+]?[0-9]+"))) return std::stoll(s);
  if (std::regex_match(s, std::regex(R"([-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?)"))) return std::stod(s);
  return s;
}

bool hasType(const Json& v, const std::string& type) {
  if (type == "object") return v.is_object();
  if (type == "array") return v.is_array();
  if (type == "string") return v.is_string();
  if (type == "boolean") return v.is_boolean();
  if (type == "integer") return v.is_number_integer();
  if (type == "number") return v.is_number();
  if (type == "null") return v.is_null();
  throw std::logic_error("unknown type " + type);
}

// Appends a message per violation, each naming where in the document it is.
void check(const Json& root, const Json& schema, const Json& v, const std::string& at,
           std::vector<std::string>& errors) {
  const auto fail = [&](const std::string& why) { errors.push_back(at + ": " + why); };
  for (const auto& [word, arg] : schema.items()) {
    if (word == "$ref") {
      const std::string ref = arg;
      ASSERT_EQ(ref.rfind("#/$defs/", 0), 0u) << ref;
      check(root, root.at("$defs").at(ref.substr(8)), v, at, errors);
    } else if (word == "type") {
      bool ok = false;
      for (const auto& t : arg.is_array() ? arg : Json::array({arg})) ok = ok || hasType(v, t);
      if (!ok) fail("not of type " + arg.dump());
    } else if (word == "enum") {
      if (std::find(arg.begin(), arg.end(), v) == arg.end()) fail(v.dump() + " is not one of " + arg.dump());
    } else if (word == "minimum" || word == "maximum" || word == "exclusiveMinimum" || word == "exclusiveMaximum") {
      if (!v.is_number()) continue;
      const double x = v, bound = arg;
      const bool ok = word == "minimum"            ? x >= bound
                      : word == "maximum"          ? x <= bound
                      : word == "exclusiveMinimum" ? x > bound
                                                   : x < bound;
      if (!ok) fail(v.dump() + " violates " + word + " " + arg.dump());
    } else if (word == "minItems") {
      if (v.is_array() && v.size() < arg.get<std::size_t>()) fail("fewer than " + arg.dump() + " items");
    } else if (word == "maxItems") {
      if (v.is_array() && v.size() > arg.get<std::size_t>()) fail("more than " + arg.dump() + " items");
    } else if (word == "minLength") {
      if (v.is_string() && v.get<std::string>().size() < arg.get<std::size_t>()) fail("shorter than " + arg.dump());
    } else if (word == "pattern") {
      if (v.is_string() && !std::regex_search(v.get<std::string>(), std::regex(arg.get<std::string>())))
        fail("does not match " + arg.dump());
    } else if (word == "items") {
      if (!v.is_array()) continue;
      for (std::size_t i = 0; i < v.size(); ++i) check(root, arg, v[i], at + "[" + std::to_string(i) + "]", errors);
    } else if (word == "properties" || word == "additionalProperties") {
      if (!v.is_object()) continue;
      const Json& properties = schema.contains("properties") ? schema["properties"] : Json::object();
      for (const auto& [key, value] : v.items()) {
        if (properties.contains(key)) {
          if (word == "properties") check(root, properties[key], value, at + "." + key, errors);
        } else if (word == "additionalProperties") {
          if (arg.is_boolean() && !arg.get<bool>()) fail("unknown key '" + key + "'");
          if (arg.is_object()) check(root, arg, value, at + "." + key, errors);
        }
      }
    } else if (word == "required") {
      if (!v.is_object()) continue;
      for (const auto& key : arg) {
        if (!v.contains(key.get<std::string>())) fail("lacks " + key.dump());
      }
    } else if (word == "anyOf") {
      bool any = false;
      for (const auto& option : arg) {
        std::vector<std::string> option_errors;
        check(root, option, v, at, option_errors);
        any = any || option_errors.empty();
      }
      if (!any) fail("matches none of the anyOf options");
    } else if (word != "description" && word != "default" && word != "title" && word != "$schema" && word != "$defs") {
      ADD_FAILURE() << "the schema uses '" << word << "', which this check does not know";
    }
  }
}

std::vector<std::string> violations(const std::string& yaml, const std::string& schema_text = configSchemaJson()) {
  const Json schema = Json::parse(schema_text);
  std::vector<std::string> errors;
  check(schema, schema, toJson(YAML::Load(yaml)), "$", errors);
  return errors;
}

TEST(ConfigDocs, ShippedPresetsSatisfyTheSchema) {
  for (const auto& name : presetNames()) {
    const auto errors = violations(*presetYaml(name));
    EXPECT_TRUE(errors.empty()) << name << ": " << (errors.empty() ? "" : errors.front());
  }
  for (const char* good :
       {"groups: Car+Van,Pedestrian\n", "groups: [{name: v, classes: [Car], stage1: {max_cost: 0.9}}]\n",
        "groups: {Pedestrian: {track: {out_patience: 40}}, v: {classes: [Car, Van]}}\n", "groups: {Pedestrian: }\n",
        "stage1: {max_cost: 2}\n"}) {
    EXPECT_TRUE(violations(good).empty()) << good;
  }
}

TEST(ConfigDocs, SchemaRejectsWhatTheLoaderRejects) {
  for (const char* bad :
       {"colour: red\n", "track: {out_patiense: 60}\n", "track: {out_patience: 0}\n", "track: {in_patience: 1.5}\n",
        "stage1: {max_cost: 0}\n", "stage1: {metric: euclid}\n", "stage2: {enabled: 'yes'}\n",
        "stage2: {history: 1025}\n", "classes: []\n", "mode: fast\n", "groups: [{stage1: {max_cost: 0.9}}]\n",
        "groups: {v: {classes: [Car], assignment: {dummy_margin: 2}}}\n", "groups: {v: {stage1: {max_cost: 3}}}\n",
        "groups: Car+\n", "groups: 3\n"}) {
    EXPECT_FALSE(violations(bad).empty()) << bad;
  }
}

// --- cort-detector's and cort-reid's key tables (service_option_tables.hpp) -----------------

const OptionTable* const kServiceTables[] = {&detectorOptionTable(), &reidOptionTable()};

TEST(ServiceConfigDocs, ReadmeReferencesAreWhatTheTablesGenerate) {
  const std::string readme = readFile(kConfigDir / "README.md");
  for (const OptionTable* t : kServiceTables) {
    EXPECT_TRUE(withOptionsReference(*t, readme) == readme)
        << "deploy/config/README.md's " << t->program << " reference differs from its key table; regenerate it with\n"
        << "  build/tools/cort-config/cort-config reference " << t->program << " --update deploy/config/README.md";
    for (const OptionKey& k : t->keys) EXPECT_NE(readme.find("| `" + k.rule.name() + "` |"), std::string::npos) << k.rule.path;
    EXPECT_THROW(withOptionsReference(*t, "no markers"), ConfigError);
  }
}

TEST(ServiceConfigDocs, SchemaFilesAreWhatTheTablesGenerate) {
  for (const OptionTable* t : kServiceTables) {
    EXPECT_TRUE(readFile(kConfigDir / (t->program + ".schema.json")) == optionsSchemaJson(*t))
        << "deploy/config/" << t->program << ".schema.json differs from its key table; regenerate it with\n"
        << "  build/tools/cort-config/cort-config schema " << t->program << " > deploy/config/" << t->program
        << ".schema.json";
    const Json schema = Json::parse(optionsSchemaJson(*t));
    for (const OptionKey& k : t->keys) {
      const Json& at = k.rule.section().empty() ? schema.at("properties").at(k.rule.path)
                                                : schema.at("properties").at(k.rule.section()).at("properties").at(k.rule.name());
      EXPECT_EQ(at.at("description"), k.rule.doc) << k.rule.path;
    }
  }
}

TEST(ServiceConfigDocs, SamplesAndPrintedDefaultsSatisfyTheSchemaAndBadFilesDoNot) {
  const std::pair<const OptionTable*, const char*> samples[] = {{&detectorOptionTable(), "detector"},
                                                               {&reidOptionTable(), "reid"}};
  for (const auto& [table, folder] : samples) {
    const std::string schema = optionsSchemaJson(*table);
    for (const auto& entry : std::filesystem::directory_iterator(kConfigDir / folder)) {
      const std::string text = readFile(entry.path());
      const auto errors = violations(text, schema);
      EXPECT_TRUE(errors.empty()) << entry.path() << ": " << (errors.empty() ? "" : errors.front());
      EXPECT_EQ(text.rfind(std::string("# yaml-language-server: $schema=../") + table->program + ".schema.json\n", 0), 0u)
          << entry.path();
    }
    const auto errors = violations(optionsYaml(*table, table->defaults()), schema);
    EXPECT_TRUE(errors.empty()) << table->program << ": " << (errors.empty() ? "" : errors.front());
  }
  const std::string detector = optionsSchemaJson(detectorOptionTable()), reid = optionsSchemaJson(reidOptionTable());
  for (const char* bad : {"colour: red\n", "backend: yolo\n", "onnx: {input_size: [640]}\n",
                          "onnx: {input_size: [4, 640]}\n", "motion: {histroy: 3}\n", "onnx: {class_map: [a]}\n"})
    EXPECT_FALSE(violations(bad, detector).empty()) << bad;
  for (const char* bad : {"onnx: {mean: [1, 2]}\n", "onnx: {std: [1, 0, 1]}\n", "limits: {max_per_class: {Car: -1}}\n",
                          "hsv: {stripes: 0}\n", "onnx: {rgb: 3}\n"})
    EXPECT_FALSE(violations(bad, reid).empty()) << bad;
}

}  // namespace
}  // namespace cort::config
