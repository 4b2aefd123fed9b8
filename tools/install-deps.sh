#!/usr/bin/env bash
# Installs the Debian 12 packages CORT needs to build, test and benchmark. Idempotent and quiet
# when everything is present.
#
#   tools/install-deps.sh          install what is missing (uses sudo when not root)
#   tools/install-deps.sh --check  list what is missing; exit 1 if anything is
set -euo pipefail

PACKAGES=(
  g++ cmake ninja-build          # toolchain
  libeigen3-dev                  # the core's only dependency
  libyaml-cpp-dev                # deploy/config YAML
  libcli11-dev                   # command-line tools
  nlohmann-json3-dev             # JSON reports
  libgtest-dev libgmock-dev      # tests
  libbenchmark-dev               # cort-bench
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools   # DDS service (services/, idl/)
  cyclonedds-dev cyclonedds-tools   # another vendor's DDS: cort-cyclone-peer and its interop test
  clang libclang-rt-14-dev       # fuzz targets (tools/fuzz.sh): clang, libFuzzer, ASan and UBSan runtimes
  iproute2                       # ip: the multi-host test's network namespaces (tools/netns-hosts.sh; unshare, nsenter, setpriv: util-linux)
  openssl libssl-dev             # DDS Security: deploy/security/make-security.sh, profile checks in cort_dds
  libopencv-dev                  # OpenCV 4.6 (find_package(OpenCV)): cort-synth's rendered frames and video, cort-detector
  python3-onnx                   # the tests' tiny ONNX models (tests/support/make_yolo_models.py, /usr/bin/python3)
  python3-matplotlib             # benchmark plots (tools/plot-bench.py, /usr/bin/python3; docs/benchmarks.md)
  libsystemd-dev pkg-config      # sd_notify for the Type=notify units (services/systemd, deploy/systemd)
  systemd                        # systemd-analyze verify on the installed units (tests/install)
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ "${1:-}" == "--check" ]]; then
  if ((${#missing[@]})); then
    printf 'missing: %s\n' "${missing[@]}"
    exit 1
  fi
  echo "all ${#PACKAGES[@]} packages present"
  exit 0
elif [[ $# -gt 0 ]]; then
  echo "usage: $0 [--check]" >&2
  exit 2
fi

((${#missing[@]})) || exit 0

SUDO=""
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "install-deps: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  SUDO="sudo"
fi
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
