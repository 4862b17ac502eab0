#!/usr/bin/env bash
# The main job: install what is missing, build, and learn rules from the bundled desktop data
# (libPRADA's demo set), printing them as the thesis writes them with their score.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/tools/setup.sh"
"$root/tools/build.sh" Release "$root/build" >/dev/null
d=$root/data/libprada/desktop
exec "$root/build/cli/rulelab" learn --symbols "$d/symbols.dat" --data "$d/data.dat" "$@"
