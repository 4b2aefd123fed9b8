#!/usr/bin/env bash
# ctest's install tests (tests/CMakeLists.txt): `cmake --install BUILD --prefix` a scratch prefix,
# then one of
#   layout     the FHS layout (bin, etc/cort, share/cort, lib/systemd/system, the package config),
#              and the installed binaries find the installed presets through CORT_CONFIG_DIR
#   consumer   configures, builds and runs tests/install/consumer against the prefix alone
#              (find_package(cort), cort::core)
#   units      systemd-analyze verify on the installed units (skipped, exit 77, without it)
#   systemd    the installed units under a real systemd: systemd as PID 1 of a private PID, mount
#              and network namespace (loopback only; container=cort-test), whose unit directory
#              holds CORT's installed units, journald's own, and empty stand-ins for the targets
#              the units name (sysinit, basic, network-online...), nothing else of the host's.
#              cort-solver@Car and cort-tracker start (the tracker's Type=notify readiness: active
#              only once its solver is matched, its STATUS naming the group), cort-record after
#              it; a replay of the sample through them is cort-track's file; a SIGKILLed solver
#              is restarted by systemd; logs are in the journal; the units stop cleanly. Skipped
#              (exit 77, saying why) where that systemd cannot run (not root, no unshare or
#              nsenter, no systemd, or it does not come up).
#
#   install_test.sh MODE BUILD_DIR SOURCE_DIR SCRATCH_DIR
set -euo pipefail
usage="usage: install_test.sh MODE BUILD_DIR SOURCE_DIR SCRATCH_DIR"
mode=${1:?$usage} build=${2:?$usage} source=${3:?$usage} scratch=${4:?$usage}
prefix="$scratch/prefix"
fail() { echo "install_test ($mode): $*" >&2; exit 1; }
rm -rf "$scratch"
mkdir -p "$scratch"
cmake --install "$build" --prefix "$prefix" >"$scratch/install.log" ||
  { cat "$scratch/install.log" >&2; fail "cmake --install failed"; }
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
systemd)
  skip() { echo "install_test (systemd): skipped: $*"; exit 77; }
  [[ $(id -u) == 0 ]] || skip "not root (systemd as PID 1 of a namespace needs it)"
  for tool in unshare nsenter systemctl journalctl ip pgrep; do command -v "$tool" >/dev/null || skip "no $tool"; done
  [[ -x /lib/systemd/systemd ]] || skip "no /lib/systemd/systemd"
  domain=33
  root="$scratch/systemd"
  units="$root/units"
  mkdir -p "$units" "$root/empty" "$root/state"
  cp "$prefix/lib/systemd/system/cort-tracker.service" "$prefix/lib/systemd/system/cort-solver@.service" "$units/"
  # The recorder must listen before the first frame (tracks are VOLATILE), so the tracker waits for
  # it (--wait-subscribers 1 below) and the recorder is not ordered after the tracker: the edit a
  # site makes for that (systemctl edit --full cort-record, docs/operating.md).
  grep -vx "After=cort-tracker.service" "$prefix/lib/systemd/system/cort-record.service" >"$units/cort-record.service"
  for u in systemd-journald.service systemd-journald.socket systemd-journald-dev-log.socket; do
    if [[ -r "/lib/systemd/system/$u" ]]; then cp "/lib/systemd/system/$u" "$units/"; fi
  done
  for t in sysinit basic shutdown network-online multi-user sockets local-fs; do
    printf '[Unit]\nDescription=%s (stand-in)\nDefaultDependencies=no\n' "$t" >"$units/$t.target"
  done
  printf '[Unit]\nDescription=cort install test\nDefaultDependencies=no\nWants=systemd-journald.socket\n' \
    >"$units/cort-test.target"
  # The site's cort.env: a domain of the test's own, the loopback profile (cort.env's default),
  # the synthetic preset and one remote group.
  sample="$prefix/share/cort/samples/synthetic"
  frames=$(awk '{print $1}' "$sample/detections.txt" | sort -n | tail -1)
  frames=$((frames + 1))
  env="$prefix/etc/cort/cort.env"
  sed -i -e "s|^CORT_DOMAIN_ID=.*|CORT_DOMAIN_ID=$domain|" -e "s|^CORT_CONFIG=.*|CORT_CONFIG=synthetic|" \
      -e "s|^CORT_TRACKER_ARGS=.*|CORT_TRACKER_ARGS=--remote-groups Car --wait-solvers 30 --solver-timeout-ms 1000 --wait-subscribers 1 --wait-timeout 60|" \
      -e "s|^CORT_RECORD_ARGS=.*|CORT_RECORD_ARGS=--format kitti|" "$env"
  # PID 1 of the test's namespaces: private /proc, /run, /dev/shm, /var/lib, /var/log and unit
  # directories, loopback only; then systemd.
  {
    echo '#!/bin/bash'
    echo 'set -e'
    echo 'ip link set lo up'
    echo 'mount -t proc proc /proc'
    echo 'mount -t tmpfs tmpfs /run'
    echo 'mount -t tmpfs tmpfs /dev/shm'
    echo 'mount -t tmpfs tmpfs /var/log'
    echo 'mount -t tmpfs tmpfs /var/lib'
    echo 'mkdir -p /var/lib/cort'
    echo "mount --bind '$root/state' /var/lib/cort"
    echo "mount --bind '$units' /etc/systemd/system"
    echo "mount --bind '$root/empty' /lib/systemd/system"
    echo "if [[ -d /usr/local/lib/systemd/system ]]; then mount --bind '$root/empty' /usr/local/lib/systemd/system; fi"
    echo 'exec env container=cort-test /lib/systemd/systemd --system --unit=cort-test.target --log-target=console'
  } >"$root/pid1.sh"
  chmod +x "$root/pid1.sh"
  unshare --pid --fork --kill-child=SIGKILL --mount --net --propagation private "$root/pid1.sh" >"$root/systemd.log" 2>&1 &
  holder=$!
  pid1=""
  cleanup() {
    if [[ -n "$pid1" ]]; then kill -9 "$pid1" 2>/dev/null || true; fi
    kill -9 "$holder" 2>/dev/null || true
    wait "$holder" 2>/dev/null || true
  }
  trap cleanup EXIT
  for ((i = 0; i < 100; i++)); do
    pid1=$(pgrep -P "$holder" -x systemd || true)
    [[ -n "$pid1" ]] && break
    sleep 0.1
  done
  [[ -n "$pid1" ]] || { cat "$root/systemd.log" >&2; skip "systemd did not start in the namespace"; }
  in_ns() { nsenter -t "$pid1" -m -p -n "$@"; }
  state=""
  for ((i = 0; i < 200; i++)); do
    state=$(in_ns systemctl is-system-running 2>/dev/null || true)
    [[ "$state" == running || "$state" == degraded ]] && break
    sleep 0.1
  done
  [[ "$state" == running || "$state" == degraded ]] ||
    { cat "$root/systemd.log" >&2; skip "systemd in the namespace did not come up (state '$state')"; }
  version=$(in_ns systemctl --version | head -1)
  journal() { in_ns journalctl --no-pager -o cat -u "$1" 2>&1; }
  show() { in_ns systemctl show -P "$2" "$1"; }
  # The solver waits for the tracker's configuration, so its start is not waited for
  # (--no-block); the tracker's returns once it is ready: its remote group's solver and the
  # recorder matched.
  in_ns systemctl start cort-record.service
  [[ $(show cort-record.service ActiveState) == active ]] || fail "cort-record.service is not active"
  in_ns systemctl start --no-block cort-solver@Car.service
  timeout 90 nsenter -t "$pid1" -m -p -n systemctl start cort-tracker.service ||
    { journal cort-tracker >&2; journal cort-solver@Car >&2; fail "cort-tracker.service did not start"; }
  [[ $(show cort-tracker.service ActiveState) == active ]] || fail "cort-tracker.service is not active"
  status=$(show cort-tracker.service StatusText)
  [[ "$status" == *Car* ]] || fail "the tracker's STATUS does not name its remote group Car: '$status'"
  for ((i = 0; i < 100; i++)); do
    [[ $(show cort-solver@Car.service ActiveState) == active ]] && break
    sleep 0.1
  done
  [[ $(show cort-solver@Car.service ActiveState) == active ]] || fail "cort-solver@Car.service is not active"
  # The sample through the units, as cort-track tracks it.
  "$prefix/bin/cort-track" -c synthetic "$sample/detections.txt" -q -o "$root/track.txt" ||
    fail "cort-track failed on the sample"
  in_ns env FASTRTPS_DEFAULT_PROFILES_FILE="$prefix/share/cort/dds/loopback.xml" \
    "$prefix/bin/cort-replay" "$sample/detections.txt" -c synthetic -q --max-speed --domain "$domain" \
    --wait-timeout 30 >"$root/replay.log" 2>&1 || { cat "$root/replay.log" >&2; fail "cort-replay failed"; }
  result="$root/state/tracks/synthetic.txt"  # the stream is named after the sample's folder
  for ((i = 0; i < 100; i++)); do
    if [[ -r "$result" ]] && cmp -s "$result" "$root/track.txt"; then break; fi
    sleep 0.1
  done
  cmp "$result" "$root/track.txt" || { journal cort-tracker >&2; fail "the recorded tracks are not cort-track's"; }
  # A solver that dies is restarted by systemd (Restart=always, after 2 s).
  pid=$(show cort-solver@Car.service MainPID)
  in_ns systemctl kill -s SIGKILL cort-solver@Car.service
  for ((i = 0; i < 100; i++)); do
    new=$(show cort-solver@Car.service MainPID)
    [[ $(show cort-solver@Car.service ActiveState) == active && "$new" != "$pid" && "$new" != 0 ]] && break
    sleep 0.1
  done
  [[ $(show cort-solver@Car.service NRestarts) -ge 1 ]] || fail "systemd did not restart the killed solver"
  # Logs go to journald through stderr, under each unit's SyslogIdentifier.
  journal cort-tracker | grep -q "^cort-tracker: domain $domain" ||
    { journal cort-tracker >&2; fail "no start-up line in the tracker's journal"; }
  journal cort-solver@Car | grep -q "^cort-solver: domain $domain" || fail "no start-up line in the solver's journal"
  in_ns systemctl stop cort-record.service cort-tracker.service cort-solver@Car.service
  for u in cort-record.service cort-tracker.service cort-solver@Car.service; do
    [[ $(show "$u" ActiveState) == inactive ]] || fail "$u did not stop: $(show "$u" ActiveState)"
    [[ $(show "$u" Result) == success ]] || fail "$u stopped with result $(show "$u" Result)"
  done
  echo "install_test (systemd): ok under $version as PID 1 of a private namespace: tracker ready with" \
       "'$status', $frames frames recorded as cort-track's, a killed solver restarted, clean stops"
  ;;
*) fail "unknown mode";;
esac
