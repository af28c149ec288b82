#!/usr/bin/env bash
# Refreshes the contract data the tests read (tests/data/conformance, tests/data/spec_example)
# from the project's shared specification folder, when it exists beside the checkout.
# The repository holds its own copy, so a plain clone builds and tests without it.
#   scripts/refresh_test_data.sh [SHARED_DIR (default ../shared)]
set -euo pipefail
cd "$(dirname "$0")/.."
shared="${1:-../shared}"
if [ ! -d "$shared/conformance" ] || [ ! -f "$shared/spec/MODEL.md" ]; then
  echo "refresh_test_data: no $shared/conformance or $shared/spec/MODEL.md; nothing to refresh" >&2
  exit 1
fi
rm -rf tests/data/conformance
cp -r "$shared/conformance" tests/data/conformance
chmod -R u+w tests/data/conformance
mkdir -p tests/data/spec_example
# The spec's example: its first two yaml blocks (team, task) and its first json block (solution).
/usr/bin/env python3 - "$shared/spec/MODEL.md" tests/data/spec_example <<'PY'
import re, sys, pathlib
text = pathlib.Path(sys.argv[1]).read_text()
blocks = re.findall(r"```(yaml|json)\n([\s\S]*?)```", text)
yaml = [b for k, b in blocks if k == "yaml"]
js = [b for k, b in blocks if k == "json"]
out = pathlib.Path(sys.argv[2])
(out / "team.yaml").write_text(yaml[0])
(out / "task.yaml").write_text(yaml[1])
(out / "solution.json").write_text(js[0])
PY
echo "refresh_test_data: tests/data/conformance and tests/data/spec_example refreshed from $shared"
