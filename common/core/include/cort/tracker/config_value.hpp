#pragma once
// The value of one configuration key (see config_keys.hpp): a bool, an integer, a number, or the
// name of one of a choice key's options ("ciou", "hungarian").

#include <string>
#include <variant>

namespace cort {

using ConfigValue = std::variant<bool, int, double, std::string>;

// The value as YAML writes it and as the key reference shows it: "true", "30", "0.7", "ciou".
// Numbers get the shortest text that reads back to the same double, always with a '.' or an
// exponent ("1.0", "0.00625", "1e-07"), so a configuration's text is a function of its values.
std::string formatConfigValue(const ConfigValue& value);

}  // namespace cort
