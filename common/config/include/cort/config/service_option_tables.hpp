#pragma once
// The key tables of cort-detector's and cort-reid's YAML configurations (option_table.hpp).
// They are here, with no OpenCV, so that cort-config can print their references and schemas;
// each service turns the values into its options (services/*/src/*_config.cpp), and a test
// checks that the tables' defaults are those options' defaults.

#include "cort/config/option_table.hpp"

namespace cort::config {

const OptionTable& detectorOptionTable();  // common/config/src/detector_option_table.cpp
const OptionTable& reidOptionTable();      // common/config/src/reid_option_table.cpp

}  // namespace cort::config
