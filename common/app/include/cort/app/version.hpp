#pragma once
// The version every CORT binary built on cort_app reports (cort-config and cort-cyclone-peer
// print the CMake project version alone): `--version` prints "<tool> <version>", and every
// `--stats` JSON carries it in its "version" field. It is the CMake project version followed by
// `git describe` of the source tree at configure time when that is a git checkout, e.g.
// "0.1.0 (git 2922cb2-dirty)".

namespace cort::app {

const char* version();

}  // namespace cort::app
