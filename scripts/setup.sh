#!/usr/bin/env bash
# Idempotent set-up: install the Debian packages fapmuscle needs (only those missing),
# check that the Python we build for is the one Blender runs.
set -euo pipefail
PKGS=(blender libopenmesh-dev libglm-dev libeigen3-dev pybind11-dev libgtest-dev libbenchmark-dev
      python3-dev python3-numpy python3-scipy python3-pytest cmake g++ clang libclang-rt-14-dev
      clang-format ffmpeg espeak-ng make
      libespeak-ng-dev espeak-ng-data pocketsphinx-en-us python3-pocketsphinx)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
PY=/usr/bin/python3
py_ver=$($PY -c 'import sys; print("%d.%d" % sys.version_info[:2])')
bl_ver=$(blender -b --factory-startup --python-expr 'import sys; print("BLPY %d.%d" % sys.version_info[:2])' 2>/dev/null | sed -n 's/^BLPY //p')
if [ "$py_ver" != "$bl_ver" ]; then
  echo "setup: Blender runs Python ${bl_ver:-unknown} but $PY is Python $py_ver;" >&2
  echo "       the native module must be built for Blender's Python. Install a matching python3-dev." >&2
  exit 1
fi
echo "setup: Debian packages present; building for Python $py_ver (the one Blender runs)"
