#!/usr/bin/env bash
# Runs a command with an X display: the current one, or a virtual one from xvfb-run
# (PCL's visualizer and VTK need an X server even to render offscreen).
set -euo pipefail
if [ -n "${DISPLAY:-}" ] && xdpyinfo >/dev/null 2>&1; then
  exec "$@"
fi
exec xvfb-run -a -s "-screen 0 1600x1200x24" "$@"
