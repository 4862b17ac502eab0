#!/usr/bin/env bash
# Installs what rulelab needs from Debian 12's archive, skipping what is already there.
# Run as root (or with sudo available). Idempotent and quiet when nothing is missing.
set -euo pipefail

packages=(
  g++ cmake ninja-build pkg-config
  libeigen3-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libbullet-dev libosmesa6-dev libpng-dev
  libcpp-httplib-dev libsqlite3-dev libnauty2-dev libbrotli-dev zlib1g-dev
)
# Extras for the test suite: the fuzzers (clang + libFuzzer runtime), the browser tests and the
# MPI sweep tests (Open MPI: optional for a build, which then has no MPI module; README.md).
if [[ "${1:-}" == "--test" ]]; then
  packages+=(clang libclang-rt-14-dev chromium nodejs npm python3 python3-yaml python3-jsonschema
             libopenmpi-dev openmpi-bin)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Node.js may come from outside Debian (a newer one is preinstalled on some machines).
if command -v node >/dev/null && command -v npm >/dev/null; then
  filtered=()
  for p in "${missing[@]}"; do [[ "$p" == nodejs || "$p" == npm ]] || filtered+=("$p"); done
  missing=("${filtered[@]+"${filtered[@]}"}")
fi
if (( ${#missing[@]} )); then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  [[ $(id -u) -eq 0 ]] || sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
