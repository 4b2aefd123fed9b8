#pragma once
// The key reference (the "## Keys" part of deploy/config/README.md) and the JSON schema of the
// YAML files (deploy/config/cort-config.schema.json), both made from the key table
// (cort/tracker/config_keys.hpp). `cort-config reference` and `cort-config schema` print them; a
// test fails when the committed copies differ.

#include <string>

namespace cort::config {

// Markdown: "## Keys", then a heading, its prose and a key table per section.
std::string keyReferenceMarkdown();

// `readme` with the text between its reference markers (<!-- BEGIN cort-config reference ... -->
// and <!-- END cort-config reference -->) replaced by keyReferenceMarkdown(). Throws ConfigError
// when the markers are missing.
std::string withKeyReference(const std::string& readme);

// A JSON Schema (draft 2020-12) of the configuration files: every key with its type, range,
// default and documentation; unknown keys are not allowed. Editors that read YAML schemas
// (yaml-language-server) use it to complete and check the files.
std::string configSchemaJson();

}  // namespace cort::config
