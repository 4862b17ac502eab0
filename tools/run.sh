#!/usr/bin/env bash
# The main job: install what is missing, build, and learn rules from the bundled desktop data.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/tools/setup.sh"
"$root/tools/build.sh" Release >/dev/null
d=$root/data/libprada/desktop
exec "$root/build/cli/rulelab" score --symbols "$d/symbols.dat" --data "$d/data.dat" \
  --rules "$d/libprada_learned_rules.dat" "$@"
