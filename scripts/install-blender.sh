#!/usr/bin/env bash
# Installs Blender as a Python module (PyPI's `bpy`) into a virtual environment, so that
# tests/blender_reader.rs can read our BVH exports with Blender's own importer.
#
#   scripts/install-blender.sh            # venv at target/blender-venv
#   MOCAPSIM_BLENDER_VENV=/some/dir scripts/install-blender.sh
#
# The venv's interpreter then is $VENV/bin/python. Running it again is cheap: it does nothing
# when the pinned bpy already imports.
#
# Why this bpy: each bpy wheel is built for one CPython minor version. bpy 5.0.1 is the newest
# release on PyPI and, like the 4.x series, ships a CPython 3.11 wheel (manylinux_2_28_x86_64),
# which is what these machines have (no 3.13 can be had from PyPI or Debian 12). Pinned so that
# every machine reads our exports with the same importer. Override with MOCAPSIM_BPY_VERSION
# (and MOCAPSIM_BLENDER_PYTHON for another interpreter).
set -euo pipefail
cd "$(dirname "$0")/.."

venv=${MOCAPSIM_BLENDER_VENV:-target/blender-venv}
version=${MOCAPSIM_BPY_VERSION:-5.0.1}
python=${MOCAPSIM_BLENDER_PYTHON:-}
if [ -z "$python" ]; then
  for candidate in python3.11 python3; do
    if command -v "$candidate" > /dev/null \
      && "$candidate" -c 'import sys; sys.exit(0 if sys.version_info[:2] == (3, 11) else 1)' 2> /dev/null; then
      python=$candidate
      break
    fi
  done
fi
if [ -z "$python" ]; then
  echo "install-blender: no CPython 3.11 found (bpy $version wheels need 3.11); set MOCAPSIM_BLENDER_PYTHON" >&2
  exit 1
fi

if [ -x "$venv/bin/python" ] \
  && "$venv/bin/python" -c "import importlib.metadata as m, sys; sys.exit(0 if m.version('bpy') == '$version' else 1)" 2> /dev/null; then
  echo "install-blender: bpy $version already installed in $venv"
  exit 0
fi

start=$(date +%s)
"$python" -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check --upgrade pip
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check "bpy==$version"
# Blender's start-up prints to stdout; the import must work without a display.
"$venv/bin/python" -c 'import bpy; print("install-blender: Blender", bpy.app.version_string)'
echo "install-blender: installed bpy $version into $venv in $(($(date +%s) - start)) s"
