#!/usr/bin/env bash
# Configures and builds rulelab. Usage: tools/build.sh [Release|Sanitize|RelWithDebInfo] [build-dir]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
type=${1:-Release}
dir=${2:-$root/build}
[[ "$type" == Sanitize && -z "${2:-}" ]] && dir=$root/build-sanitize
cmake -S "$root" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE="$type" >/dev/null
ninja -C "$dir" "${@:3}"
