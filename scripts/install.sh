#!/usr/bin/env bash
# Install puppeteer and everything it needs on a Debian machine.
#
# System packages: Mesa (llvmpipe through EGL draws without a GPU or display), Xvfb (a virtual
# display for the window tests), the X libraries GLFW loads, ALSA's library for MIDI. Then a
# virtual environment in .venv with puppeteer (editable) and its test tools. Safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."

if command -v apt-get >/dev/null 2>&1; then
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  want="libegl1 libgl1 libgl1-mesa-dri libgles2 xvfb xauth libx11-6 libxrandr2 libxinerama1 libxcursor1 libxi6 libxxf86vm1 libasound2"
  command -v npm >/dev/null 2>&1 || want="$want nodejs npm"      # the tests' glTF validator
  python3 -c "import ensurepip" 2>/dev/null || want="$want python3-venv"
  missing=""
  for p in $want; do dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"; done
  if [ -n "$missing" ]; then
    echo "install.sh: installing system packages:$missing"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends $missing >/dev/null
  fi
fi

[ -x .venv/bin/python ] || python3 -m venv .venv
.venv/bin/python -m pip install -q --disable-pip-version-check --upgrade pip
.venv/bin/python -m pip install -q --disable-pip-version-check -e ".[test]"
# The Khronos glTF validator (npm package gltf-validator) checks every exported .glb in the tests.
if command -v npm >/dev/null 2>&1; then
  npm install --prefix tests/node --no-audit --no-fund --silent >/dev/null
fi
echo "install.sh: ready (.venv/bin/puppeteer)"
