#!/bin/bash
# Runs a command as if the CPU had a 48 KiB 12-way L1d and a 1 MiB L2 (Intel Ice Lake and
# later, AMD Zen 5): a copy of /sys/devices/system/cpu/cpu*/cache with those sizes is
# bind-mounted over the real one in a private mount namespace (needs root; `unshare -m`).
# gemm reads these files to choose its blocking; nothing else of ours reads them.
#   docs/benchmarks/gemm_cache_blocking/fake_l1.sh target/release/ftcpg train --config ...
set -euo pipefail
fake=$(mktemp -d)
for cpu in /sys/devices/system/cpu/cpu[0-9]*; do
  [ -d "$cpu/cache" ] || continue
  for index in "$cpu"/cache/index*; do
    d="$fake/$(basename "$cpu")/$(basename "$index")"
    mkdir -p "$d"
    for f in level type size ways_of_associativity coherency_line_size shared_cpu_list number_of_sets; do
      cat "$index/$f" > "$d/$f"
    done
    case "$(cat "$index/level") $(cat "$index/type")" in
      "1 Data") echo 48K > "$d/size"; echo 12 > "$d/ways_of_associativity" ;;
      "2 Unified") echo 1024K > "$d/size" ;;
    esac
  done
done
exec unshare -m bash -c '
  fake=$1; shift
  for d in "$fake"/cpu*; do mount --bind "$d" "/sys/devices/system/cpu/$(basename "$d")/cache"; done
  exec "$@"' bash "$fake" "$@"
