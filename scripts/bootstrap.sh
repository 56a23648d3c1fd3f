#!/usr/bin/env bash
# Fresh machine to built package: .venv with the pinned wheels, then colcon build.
# Idempotent: reinstalls only when requirements.txt changed; always rebuilds (seconds).
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$top"
PY="${PYTHON:-python3}"
mkdir -p log
if [ ! -x .venv/bin/python ]; then
  "$PY" -m venv .venv
fi
stamp=.venv/.requirements.sha
want="$(sha256sum requirements.txt | cut -d' ' -f1)"
if [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
  # pip's own chatter (this machine's mirror warnings) goes to a log; shown if it fails
  .venv/bin/python -m pip install --quiet --disable-pip-version-check -r requirements.txt \
    > log/pip-install.txt 2>&1 || { tail -40 log/pip-install.txt >&2; exit 1; }
  echo "$want" > "$stamp"
fi
# shellcheck disable=SC1091
. .venv/bin/activate
. scripts/env.sh
colcon --log-base log build --base-paths . --build-base build --install-base install \
  > log/colcon-build.txt 2>&1 || {
  cat log/colcon-build.txt >&2; echo "colcon build failed" >&2; exit 1; }
# Compile the control-law kernels once, for the source tree (tests, tools) and for the
# installed package (the nodes): later processes load the cached machine code. What this
# says goes to stderr: a tool's stdout (a --json summary) is the tool's alone.
warm='from adrc_attitude.core import kernel as c; from sim_plant import kernel as p
print(f"kernels compiled or loaded: control laws {c.warm():.2f} s, plant {p.warm():.2f} s")'
python -c "$warm" >&2
(set +u; . install/setup.bash; cd /; python -c "$warm") >&2
# The batch simulators' loops (tests, tune, robustness, campaigns from the source tree):
# each some 20-40 s to compile on an empty cache.
python -c 'from adrc_attitude.sim import batch_kernel as b, timed_kernel as t
print(f"batch simulator loops compiled or loaded: ideal {b.warm():.2f} s, timed {t.warm():.2f} s")' >&2
