// The reader and writer of key-table configurations (option_table.hpp), on the shared strict-YAML
// glue of yaml_document.hpp.

#include "cort/config/option_table.hpp"

#include <stdexcept>

#include "yaml_document.hpp"

namespace cort::config {

namespace {

std::vector<std::string> topLevelNames(const OptionTable& table) {
  std::vector<std::string> names;
  for (const OptionKey& k : table.keys) {
    const std::string n = k.rule.section().empty() ? k.rule.path : k.rule.section();
    if (names.empty() || names.back() != n) names.push_back(n);
  }
  return names;
}

std::vector<std::string> sectionKeys(const OptionTable& table, const std::string& section) {
  std::vector<std::string> names;
  for (const OptionKey& k : table.keys)
    if (k.rule.section() == section) names.push_back(k.rule.name());
  return names;
}

bool isSection(const OptionTable& table, const std::string& name) {
  for (const OptionKey& k : table.keys)
    if (k.rule.section() == name) return true;
  return false;
}

OptionValue fromScalar(const ConfigValue& v) {
  return std::visit([](const auto& x) -> OptionValue { return x; }, v);
}

class Reader {
 public:
  Reader(const OptionTable& table, const std::string& source) : table_(table), source_(source) {}

  OptionValues read(const YAML::Node& root) const {
    OptionValues values = table_.defaults();
    if (!root.IsDefined() || root.IsNull()) return values;
    if (!root.IsMap()) failAt(source_, root.Mark(), "the configuration must be a mapping");
    for (const auto& entry : root) {
      const std::string name = keyName(entry.first);
      const OptionKey* key = table_.find(name);
      if (key != nullptr && key->rule.section().empty()) {
        values[name] = value(entry.second, *key, name);
      } else if (isSection(table_, name)) {
        if (!entry.second.IsMap()) failAt(source_, entry.second.Mark(), "'" + name + "' must be a mapping");
        for (const auto& item : entry.second) {
          const std::string sub = keyName(item.first);
          const OptionKey* k = table_.find(name + "." + sub);
          if (k == nullptr)
            failAt(source_, item.first.Mark(), "unknown key '" + name + "." + sub + "' (known: " +
                                                   joinedNames(sectionKeys(table_, name)) + ")");
          values[k->rule.path] = value(item.second, *k, k->rule.path);
        }
      } else {
        failAt(source_, entry.first.Mark(),
               "unknown key '" + name + "' (known: " + joinedNames(topLevelNames(table_)) + ")");
      }
    }
    return values;
  }

 private:
  std::string keyName(const YAML::Node& key) const {
    if (!key.IsScalar()) failAt(source_, key.Mark(), "a key must be a name");
    return key.Scalar();
  }

  std::string name(const YAML::Node& n, const std::string& shown) const {
    if (!n.IsScalar() || n.Scalar().empty()) failAt(source_, n.Mark(), "'" + shown + "' must be a non-empty name");
    return n.Scalar();
  }

  OptionValue value(const YAML::Node& n, const OptionKey& key, const std::string& shown) const {
    switch (key.kind) {
      case OptionKind::Scalar:
        return fromScalar(readScalarValue(n, key.rule, shown, source_));
      case OptionKind::Text:
        if (!n.IsScalar()) failAt(source_, n.Mark(), "'" + shown + "' must be a string");
        return n.Scalar();
      case OptionKind::Numbers: {
        if (!n.IsSequence() || n.size() != key.count)
          failAt(source_, n.Mark(), "'" + shown + "' must be a list of " + std::to_string(key.count) +
                                        (key.rule.type == ConfigType::Integer ? " integers" : " numbers"));
        std::vector<double> out;
        for (std::size_t i = 0; i < n.size(); ++i) {
          const ConfigValue v = readScalarValue(n[i], key.rule, shown + "[" + std::to_string(i) + "]", source_);
          out.push_back(std::holds_alternative<int>(v) ? std::get<int>(v) : std::get<double>(v));
        }
        return out;
      }
      case OptionKind::NameMap: {
        if (!n.IsMap()) failAt(source_, n.Mark(), "'" + shown + "' must be a mapping of names to names");
        std::map<std::string, std::string> out;
        for (const auto& entry : n) {
          const std::string from = name(entry.first, shown);
          out[from] = name(entry.second, shown + "." + from);
        }
        return out;
      }
      case OptionKind::Counts: {
        if (!n.IsMap()) failAt(source_, n.Mark(), "'" + shown + "' must be a mapping of names to integers");
        std::map<std::string, int> out;
        for (const auto& entry : n) {
          const std::string from = name(entry.first, shown);
          out[from] = std::get<int>(readScalarValue(entry.second, key.rule, shown + "." + from, source_));
        }
        return out;
      }
    }
    failAt(source_, n.Mark(), "'" + shown + "' cannot be read here");
  }

  const OptionTable& table_;
  const std::string& source_;
};

YAML::Node scalarNode(const std::string& text) { return YAML::Node(text); }

YAML::Node valueNode(const OptionKey& key, const OptionValue& v) {
  return std::visit(
      [&](const auto& x) -> YAML::Node {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, std::vector<double>>) {
          YAML::Node list(YAML::NodeType::Sequence);
          for (const double d : x) {
            list.push_back(key.rule.type == ConfigType::Integer ? scalarNode(std::to_string(static_cast<long long>(d)))
                                                                : scalarNode(formatConfigValue(d)));
          }
          list.SetStyle(YAML::EmitterStyle::Flow);
          return list;
        } else if constexpr (std::is_same_v<T, std::map<std::string, std::string>> ||
                             std::is_same_v<T, std::map<std::string, int>>) {
          YAML::Node map(YAML::NodeType::Map);
          for (const auto& [from, to] : x) {
            if constexpr (std::is_same_v<T, std::map<std::string, int>>) map[from] = std::to_string(to);
            else map[from] = to;
          }
          map.SetStyle(YAML::EmitterStyle::Flow);
          return map;
        } else if constexpr (std::is_same_v<T, std::string>) {
          return scalarNode(x);
        } else {
          return scalarNode(formatConfigValue(ConfigValue(x)));
        }
      },
      v);
}

template <typename T>
const T& typed(const OptionValues& v, const std::string& path) {
  const auto it = v.find(path);
  if (it == v.end() || !std::holds_alternative<T>(it->second))
    throw std::logic_error("configuration key '" + path + "' is not of the type asked for");
  return std::get<T>(it->second);
}

}  // namespace

const OptionKey* OptionTable::find(const std::string& path) const {
  for (const OptionKey& k : keys)
    if (k.rule.path == path) return &k;
  return nullptr;
}

OptionValues OptionTable::defaults() const {
  OptionValues values;
  for (const OptionKey& k : keys) values[k.rule.path] = k.default_value;
  return values;
}

OptionValues parseOptions(const OptionTable& table, const std::string& yaml, const std::string& source,
                          const std::vector<std::string>& overrides) {
  YAML::Node root = loadOneDocument(yaml, source);
  const Reader reader(table, source);
  for (const auto& o : overrides) {
    applyOverride(root, o, source);
    try {
      (void)reader.read(root);
    } catch (const ConfigError& e) {
      throw ConfigError("--set " + o + ": " + e.what());
    }
  }
  return reader.read(root);
}

OptionValues loadOptions(const OptionTable& table, const std::string& path, const std::vector<std::string>& overrides) {
  if (path.empty()) return parseOptions(table, "", "", overrides);  // no file: messages name the key alone
  return parseOptions(table, readConfigFile(path), path, overrides);
}

std::string optionsYaml(const OptionTable& table, const OptionValues& values) {
  YAML::Node root(YAML::NodeType::Map);
  for (const OptionKey& k : table.keys) {
    const auto it = values.find(k.rule.path);
    const YAML::Node v = valueNode(k, it == values.end() ? k.default_value : it->second);
    if (k.rule.section().empty()) root[k.rule.path] = v;
    else root[k.rule.section()][k.rule.name()] = v;
  }
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

bool boolOption(const OptionValues& v, const std::string& path) { return typed<bool>(v, path); }
int intOption(const OptionValues& v, const std::string& path) { return typed<int>(v, path); }
double numberOption(const OptionValues& v, const std::string& path) {
  const auto it = v.find(path);
  if (it != v.end() && std::holds_alternative<int>(it->second)) return std::get<int>(it->second);
  return typed<double>(v, path);
}
const std::string& textOption(const OptionValues& v, const std::string& path) { return typed<std::string>(v, path); }
const std::vector<double>& numbersOption(const OptionValues& v, const std::string& path) {
  return typed<std::vector<double>>(v, path);
}
const std::map<std::string, std::string>& nameMapOption(const OptionValues& v, const std::string& path) {
  return typed<std::map<std::string, std::string>>(v, path);
}
const std::map<std::string, int>& countsOption(const OptionValues& v, const std::string& path) {
  return typed<std::map<std::string, int>>(v, path);
}

}  // namespace cort::config
