#!/usr/bin/env bash
# Runs a command with an X display: the current one, or a virtual one from xvfb-run
# (PCL's visualizer and VTK need an X server even to render offscreen). -noreset: by default Xvfb
# resets when its last client leaves, and a client connecting during the reset is refused (VTK
# then aborts with "bad X server connection"): ctest -j2 runs two picture tests side by side.
set -euo pipefail
if [ -n "${DISPLAY:-}" ] && xdpyinfo >/dev/null 2>&1; then
  exec "$@"
fi
exec xvfb-run -a -s "-screen 0 1600x1200x24 -noreset" "$@"
