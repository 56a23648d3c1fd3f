# Sourced by run.sh and test.sh: bootstrap (venv, pinned wheels, colcon build), then the
# environment a ROS user gets from `source install/setup.bash`, with DDS on this host.
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
mkdir -p "$top/log"
"$top/scripts/bootstrap.sh"
cd "$top"
. .venv/bin/activate
. scripts/env.sh
set +u; . install/setup.bash; set -u   # colcon scripts read unset variables
