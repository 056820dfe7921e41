#!/usr/bin/env bash
# Install everything, then run the main job: the live face with the demo show's simulated
# controllers. With a display that is the window; without one (a server, CI, a container) the same
# loop runs headless for ten seconds and leaves a screenshot of its last frame and its statistics.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install.sh
show=configs/shows/demo.toml
if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
  exec .venv/bin/puppeteer live --config "$show" "$@"
fi
echo "quickstart: no display; running the live loop offscreen for 600 frames (about 10 s)"
.venv/bin/puppeteer live --config "$show" --offscreen --frames 600 --screenshot live-offscreen.png --stats "$@"
echo "quickstart: the last frame is in live-offscreen.png; on a desktop the same command opens the window"
