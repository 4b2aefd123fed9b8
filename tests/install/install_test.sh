#!/usr/bin/env bash
# ctest's install tests (tests/CMakeLists.txt): `cmake --install BUILD --prefix` a scratch prefix,
# then one of
#   layout     the FHS layout (bin, etc/cort, share/cort, lib/systemd/system, the package config),
#              and the installed binaries find the installed presets through CORT_CONFIG_DIR
#   consumer   configures, builds and runs tests/install/consumer against the prefix alone
#              (find_package(cort), cort::core)
#   units      systemd-analyze verify on the installed units (skipped, exit 77, without it)
#
#   install_test.sh MODE BUILD_DIR SOURCE_DIR SCRATCH_DIR
set -euo pipefail
mode=$1 build=$2 source=$3 scratch=$4
prefix="$scratch/prefix"
rm -rf "$scratch"
mkdir -p "$scratch"
cmake --install "$build" --prefix "$prefix" >"$scratch/install.log"
fail() { echo "install_test ($mode): $*" >&2; exit 1; }
need() { for f; do [[ -e "$prefix/$f" ]] || fail "missing after cmake --install: $prefix/$f"; done; }

case "$mode" in
layout)
  need bin/cort-track bin/cort-config bin/cort-tracker bin/cort-solver bin/cort-record bin/cort-replay \
       bin/cort-detector bin/cort-reid \
       etc/cort/kitti.yaml etc/cort/mot.yaml etc/cort/default.yaml etc/cort/synthetic.yaml \
       etc/cort/cort-config.schema.json etc/cort/detector/motion.yaml etc/cort/reid/hsv-stripes.yaml etc/cort/cort.env \
       share/cort/dds/loopback.xml share/cort/dds/shm.xml share/cort/dds/multihost.xml \
       share/cort/security/make-security.sh share/cort/samples/synthetic/detections.txt \
       share/cort/systemd/cort.env share/doc/cort/operating.md \
       lib/systemd/system/cort-tracker.service "lib/systemd/system/cort-solver@.service" \
       lib/systemd/system/cort-detector.service lib/systemd/system/cort-reid.service \
       lib/systemd/system/cort-record.service \
       include/cort/tracker/tracker.hpp lib/cmake/cort/cortConfig.cmake lib/cmake/cort/cortConfigVersion.cmake
  cmp "$source/deploy/config/kitti.yaml" "$prefix/etc/cort/kitti.yaml" || fail "etc/cort/kitti.yaml differs from deploy/config"
  # The units and the environment file name the prefix they were installed to.
  grep -qx "ExecStart=$prefix/bin/cort-tracker \$CORT_TRACKER_ARGS" "$prefix/lib/systemd/system/cort-tracker.service" ||
    fail "cort-tracker.service does not start $prefix/bin/cort-tracker"
  grep -qx "EnvironmentFile=-$prefix/etc/cort/cort.env" "$prefix/lib/systemd/system/cort-tracker.service" ||
    fail "cort-tracker.service does not read $prefix/etc/cort/cort.env"
  grep -qx "FASTRTPS_DEFAULT_PROFILES_FILE=$prefix/share/cort/dds/loopback.xml" "$prefix/etc/cort/cort.env" ||
    fail "cort.env does not name $prefix/share/cort/dds/loopback.xml"
  if grep -rn "@CORT_" "$prefix/etc/cort/cort.env" "$prefix/lib/systemd/system/"; then fail "unsubstituted @CORT_...@ above"; fi
  # An edited cort.env survives a second install.
  echo "CORT_DOMAIN_ID=31" >>"$prefix/etc/cort/cort.env"
  cmake --install "$build" --prefix "$prefix" >/dev/null
  grep -qx "CORT_DOMAIN_ID=31" "$prefix/etc/cort/cort.env" || fail "a second install overwrote the site's cort.env"
  # The installed binaries, on the installed configuration directory: a preset name is the file.
  echo "classes: [car]  # edited" >"$prefix/etc/cort/site.yaml"
  out=$(CORT_CONFIG_DIR="$prefix/etc/cort" CORT_CONFIG=site "$prefix/bin/cort-track" "$prefix/share/cort/samples/synthetic/detections.txt" --print-config)
  grep -q "^classes: \[car\]" <<<"$out" || fail "cort-track with CORT_CONFIG=site did not read etc/cort/site.yaml: $out"
  "$prefix/bin/cort-tracker" --version >/dev/null || fail "installed cort-tracker --version failed"
  echo "install_test (layout): ok, $(find "$prefix" -type f | wc -l) files under $prefix"
  ;;
consumer)
  # Only the prefix: no CORT source or build folder on the consumer's paths.
  launcher=()
  [[ -n "${CORT_CONSUMER_LAUNCHER:-}" ]] && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER="$CORT_CONSUMER_LAUNCHER")
  cmake -S "$source/tests/install/consumer" -B "$scratch/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" \
        "${launcher[@]}" >"$scratch/consumer-configure.log" || { cat "$scratch/consumer-configure.log"; fail "configure failed"; }
  cmake --build "$scratch/consumer" >"$scratch/consumer-build.log" || { cat "$scratch/consumer-build.log"; fail "build failed"; }
  "$scratch/consumer/cort_consumer"
  ;;
units)
  if ! command -v systemd-analyze >/dev/null; then
    echo "install_test (units): skipped: no systemd-analyze on this machine (Debian's systemd package has it)"
    exit 77
  fi
  units="$prefix/lib/systemd/system"
  # A template is verified through an instance: cort-solver@Car.service.
  cp "$units/cort-solver@.service" "$units/cort-solver@Car.service"
  # --man=no: the Documentation= pages are files, not man pages. --recursive-errors=no: the units'
  # dependencies outside CORT's (network-online.target) are the host's business.
  if ! out=$(cd "$units" && SYSTEMD_LOG_LEVEL=notice systemd-analyze verify --man=no --recursive-errors=no \
               cort-tracker.service cort-solver@Car.service cort-record.service cort-reid.service \
               cort-detector.service 2>&1); then
    echo "$out" >&2
    fail "systemd-analyze verify failed"
  fi
  # It exits 0 for some findings it prints, so any line naming a CORT unit is a failure too.
  if grep -i "cort-" <<<"$out"; then fail "systemd-analyze verify found the above"; fi
  echo "install_test (units): ok, systemd-analyze verify passed on the 5 units ($(systemd-analyze --version | head -1))"
  ;;
*) fail "unknown mode";;
esac
