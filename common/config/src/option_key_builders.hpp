#pragma once
// Short constructors for the entries of an OptionTable (option_table.hpp).

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cort/config/option_table.hpp"

namespace cort::config::keys {

inline ConfigBound atLeast(double v) { return {v, true}; }
inline ConfigBound above(double v) { return {v, false}; }
inline ConfigBound atMost(double v) { return {v, true}; }
inline const std::optional<ConfigBound> kNone;

inline OptionKey make(std::string path, OptionKind kind, ConfigType type, OptionValue value, std::string doc,
                      std::optional<ConfigBound> min = {}, std::optional<ConfigBound> max = {}) {
  OptionKey k;
  k.rule.path = std::move(path);
  k.rule.type = type;
  k.rule.min = min;
  k.rule.max = max;
  k.rule.doc = std::move(doc);
  k.kind = kind;
  k.default_value = std::move(value);
  return k;
}

inline OptionKey boolean(std::string path, bool value, std::string doc) {
  return make(std::move(path), OptionKind::Scalar, ConfigType::Boolean, value, std::move(doc));
}
inline OptionKey integer(std::string path, int value, std::optional<ConfigBound> min, std::optional<ConfigBound> max,
                         std::string doc) {
  return make(std::move(path), OptionKind::Scalar, ConfigType::Integer, value, std::move(doc), min, max);
}
inline OptionKey number(std::string path, double value, std::optional<ConfigBound> min, std::optional<ConfigBound> max,
                        std::string doc) {
  return make(std::move(path), OptionKind::Scalar, ConfigType::Number, value, std::move(doc), min, max);
}
inline OptionKey choice(std::string path, std::vector<std::string> choices, std::string doc) {
  OptionKey k = make(std::move(path), OptionKind::Scalar, ConfigType::Choice, choices.front(), std::move(doc));
  k.rule.choices = std::move(choices);
  return k;
}
// A Text or NameMap key does not read rule.type (Choice with no choices stands in).
inline OptionKey text(std::string path, std::string value, std::string doc) {
  return make(std::move(path), OptionKind::Text, ConfigType::Choice, std::move(value), std::move(doc));
}
// `count` numbers (ConfigType::Integer: whole ones), each within min/max.
inline OptionKey numbers(std::string path, ConfigType type, std::vector<double> value, std::optional<ConfigBound> min,
                         std::optional<ConfigBound> max, std::string doc) {
  OptionKey k = make(std::move(path), OptionKind::Numbers, type, value, std::move(doc), min, max);
  k.count = value.size();
  return k;
}
inline OptionKey nameMap(std::string path, std::string doc) {
  return make(std::move(path), OptionKind::NameMap, ConfigType::Choice, std::map<std::string, std::string>{},
              std::move(doc));
}
inline OptionKey counts(std::string path, std::optional<ConfigBound> min, std::optional<ConfigBound> max,
                        std::string doc) {
  return make(std::move(path), OptionKind::Counts, ConfigType::Integer, std::map<std::string, int>{}, std::move(doc),
              min, max);
}

}  // namespace cort::config::keys
