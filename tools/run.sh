#!/usr/bin/env bash
# The main job: install what is missing, build, and serve the API and the dashboard with a ready
# demo session: a planning session in the thesis's desk scenario (incremental learning with exact
# reduction; random actions for 100 steps, then towers of three planned with the learned rules).
# Extra arguments go to `rulelab serve` (e.g. --port 9000, --host 0.0.0.0 --token T).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/tools/setup.sh"
# Only the program (and the modules it loads): not the tests and benchmarks, which
# tools/test.sh builds.
"$root/tools/build.sh" Release "$root/build" rulelab >/dev/null
cd "$root"
exec "$root/build/cli/rulelab" serve --demo --db "$root/rulelab.db" --web "$root/web" --data "$root/data" \
  --openapi "$root/api/openapi.yaml" "$@"
