#pragma once
// Pieces of the generated key references and schemas that the tracker's (config_reference.cpp,
// config_schema.cpp) and the key tables' (option_reference.cpp) share.

#include <string>

#include <nlohmann/json.hpp>

#include "cort/tracker/config_keys.hpp"

namespace cort::config {

// The "type" column: "bool", "int ≥ 1", "number in (0, 2]", "`iou`, `giou`", ...
std::string keyTypeText(const ConfigKey& key);
// `text` fit for a markdown table cell ('|' escaped).
std::string markdownCell(const std::string& text);

// The schema of one value of `key`'s type: type, enum, minimum/maximum; no default or description.
nlohmann::ordered_json keyTypeSchema(const ConfigKey& key);

}  // namespace cort::config
