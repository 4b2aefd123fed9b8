#!/usr/bin/env bash
# Several "hosts" on this machine: network namespaces, each with its own /dev/shm, joined by veth
# pairs through a bridge in a namespace of its own, and to nothing else. Used by
# tests/integration/multihost_test.cpp and tools/bench-pipeline.sh --netns. See --help.
set -euo pipefail

usage() {
  cat <<'EOF'
tools/netns-hosts.sh: network namespaces as hosts, joined by a private bridge (needs root).

  netns-hosts.sh hold DIR HOST...     make the hosts, write DIR/ready, and hold them until this
                                      script is stopped (SIGTERM/SIGINT) or its parent exits;
                                      then remove everything
  netns-hosts.sh exec DIR HOST CMD... run CMD in HOST (network, and its own /dev/shm); exec's it,
                                      so the pid is CMD's
  netns-hosts.sh link DIR HOST up|down  the HOST's cable: its port on the bridge up or down
  netns-hosts.sh addr N               the address of the N-th host (1-based): 10.77.0.N

The N-th HOST named to `hold` is 10.77.0.N/24 on its eth0, and has loopback; the bridge's own
namespace ("switch") is 10.77.0.254 on br0 (e.g. for a discovery server: `exec DIR switch ...`).
Multicast is routed on eth0 (224.0.0.0/4) and the bridge floods it (no snooping), so Fast DDS's
simple discovery works between the hosts. No namespace has any other interface, so nothing can
leave through the machine's interfaces. Each host has a private tmpfs on /dev/shm (/dev/shm is
not per network namespace): nothing can pass between hosts through shared memory.

Cleanup: each namespace is held by one `sleep` process that dies with this script (its
parent-death signal), and a namespace with no process left is gone, with its veth. `hold` also
stops when its parent process exits (a test killed by a timeout), so nothing outlives a run.
When `hold` stops, every process still on one of its hosts is killed (SIGKILL): stop the
processes started with `exec` first, so that they can exit cleanly.

`hold` exits 77 with a line saying why when namespaces cannot be made here (not root, no
`ip`/`unshare`/`nsenter`/`setpriv`, no CAP_NET_ADMIN, no veth or bridge support).
EOF
}

die() { echo "netns-hosts: $*" >&2; exit 1; }
skip() { echo "netns-hosts: cannot make network namespaces here: $*" >&2; exit 77; }

host_pid() {  # DIR HOST
  [[ -s "$1/$2.pid" ]] || die "no host '$2' in $1 (is 'hold' running?)"
  cat "$1/$2.pid"
}
ns_exec() {  # PID CMD...
  local pid=$1; shift
  exec nsenter --net="/proc/$pid/ns/net" --mount="/proc/$pid/ns/mnt" --wd="$PWD" -- "$@"
}
in_ns() {  # PID CMD... (network only: the switch's and the hosts' links)
  local pid=$1; shift
  nsenter --net="/proc/$pid/ns/net" -- "$@"
}

hold() {
  local dir=$1; shift
  (( $# >= 1 )) || die "hold: name at least one host"
  (( $# <= 200 )) || die "hold: at most 200 hosts"
  [[ $(id -u) == 0 ]] || skip "not root (run as root, or inside a user namespace with CAP_NET_ADMIN)"
  local tool
  for tool in ip unshare nsenter setpriv; do
    command -v "$tool" >/dev/null || skip "'$tool' is missing (Debian: iproute2, util-linux)"
  done
  mkdir -p "$dir"
  dir=$(cd "$dir" && pwd)
  rm -f "$dir"/*.pid "$dir"/*.pid.tmp "$dir"/*.index "$dir/ready"
  # Globals, not locals: the EXIT trap runs teardown after hold has returned.
  parent=$PPID pids=() hold_dir=$dir
  teardown() {
    trap - EXIT INT TERM
    # Whatever still runs on a host (a daemon's orphaned child, say) would keep its namespace:
    # every process in one of the namespaces goes, then the holders.
    local p q namespaces=" "
    local ns
    for p in "${pids[@]:-}"; do
      ns=""
      [[ -n "$p" ]] && ns=$(readlink "/proc/$p/ns/net" 2>/dev/null || true)
      # (A holder already gone names no namespace: an empty entry would match every process
      # whose own readlink fails.)
      [[ -n "$ns" ]] && namespaces+="$ns "
    done
    for q in /proc/[0-9]*; do
      [[ "$namespaces" == *" $(readlink "$q/ns/net" 2>/dev/null) "* ]] && kill -KILL "${q#/proc/}" 2>/dev/null || true
    done
    for p in "${pids[@]:-}"; do [[ -n "$p" ]] && kill -KILL "$p" 2>/dev/null || true; done
    wait 2>/dev/null || true
    rm -f "$hold_dir"/*.pid "$hold_dir"/*.pid.tmp "$hold_dir"/*.index "$hold_dir/ready"
  }
  trap teardown EXIT
  trap 'exit 0' INT TERM
  # One holder per namespace: a new network and mount namespace, a private /dev/shm, and a
  # sleep that dies when this script does (setpriv's parent-death signal survives the execs).
  make_ns() {  # NAME
    setpriv --pdeathsig KILL unshare --net --mount --propagation private \
      sh -c 'mount -t tmpfs -o size=256m,mode=1777 tmpfs /dev/shm && exec sleep infinity' </dev/null >/dev/null 2>&1 &
    pids+=($!)
    echo $! >"$dir/$1.pid.tmp"
  }
  make_ns switch
  local name
  for name in "$@"; do
    [[ "$name" =~ ^[a-z][a-z0-9_-]{0,30}$ && "$name" != switch ]] || die "hold: '$name' is not a host name ([a-z][a-z0-9_-]*, not 'switch')"
    make_ns "$name"
  done
  # Wait until each holder is in its namespaces (its /dev/shm mounted, so sleep runs).
  local p i
  for p in "${pids[@]}"; do
    for ((i = 0; i < 200; ++i)); do
      [[ "$(readlink "/proc/$p/exe" 2>/dev/null)" == */sleep ]] && break
      kill -0 "$p" 2>/dev/null || skip "unshare --net --mount failed (no CAP_NET_ADMIN / CAP_SYS_ADMIN?)"
      sleep 0.01
    done
    [[ "$(readlink "/proc/$p/exe" 2>/dev/null)" == */sleep ]] || skip "a namespace holder did not start"
  done
  local switch=${pids[0]}
  in_ns "$switch" ip link set lo up
  in_ns "$switch" ip link add br0 type bridge mcast_snooping 0 2>/dev/null || skip "no bridge support (ip link add type bridge failed)"
  in_ns "$switch" ip addr add 10.77.0.254/24 dev br0
  in_ns "$switch" ip link set br0 up
  local n=1
  for name in "$@"; do
    p=${pids[$n]}
    in_ns "$switch" ip link add "port$n" type veth peer name eth0 netns "$p" 2>/dev/null ||
      skip "no veth support (ip link add type veth failed)"
    in_ns "$switch" ip link set "port$n" master br0 up
    in_ns "$p" ip link set lo up
    in_ns "$p" ip addr add "10.77.0.$n/24" dev eth0
    in_ns "$p" ip link set eth0 multicast on up
    in_ns "$p" ip route add 224.0.0.0/4 dev eth0
    echo "$n" >"$dir/$name.index"
    n=$((n + 1))
  done
  for name in switch "$@"; do mv "$dir/$name.pid.tmp" "$dir/$name.pid"; done
  : >"$dir/ready"
  echo "netns-hosts: $* (10.77.0.1-$#) and switch (10.77.0.254) ready in $dir" >&2
  # Hold until stopped, or until the parent (the test, the bench) is gone: this script is then
  # someone else's child (a dead parent not yet reaped still answers kill -0).
  parent_of_this() { local pid comm state ppid; read -r pid comm state ppid _ </proc/$$/stat; echo "$ppid"; }
  while [[ "$(parent_of_this)" == "$parent" ]]; do
    for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null || die "a namespace holder died"; done
    sleep 0.2 &
    wait $! || true
  done
}

cmd=${1:-}
case "$cmd" in
  -h|--help) usage ;;
  hold) (( $# >= 3 )) || { usage >&2; exit 2; }; shift; hold "$@" ;;
  exec)
    (( $# >= 4 )) || { usage >&2; exit 2; }
    dir=$2 host=$3; shift 3
    ns_exec "$(host_pid "$dir" "$host")" "$@" ;;
  link)
    (( $# == 4 )) && [[ "$4" == up || "$4" == down ]] || { usage >&2; exit 2; }
    [[ -s "$2/$3.index" ]] || die "no host '$3' in $2"
    in_ns "$(host_pid "$2" switch)" ip link set "port$(cat "$2/$3.index")" "$4" ;;
  addr) (( $# == 2 )) && [[ "$2" =~ ^[1-9][0-9]{0,2}$ ]] || { usage >&2; exit 2; }; echo "10.77.0.$2" ;;
  *) usage >&2; exit 2 ;;
esac
