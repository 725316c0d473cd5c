#!/usr/bin/env bash
# Installs the Khronos glTF validator (npm package gltf-validator) for the glTF export tests and
# prints the folder it is in. The folder is $MOCAPSIM_GLTF_VALIDATOR_DIR, else target/gltf-validator
# (where crates/gltf/tests/validator.rs looks). Running it again is a no-op once installed.
set -euo pipefail
cd "$(dirname "$0")/.."
version=2.0.0-dev.3.10
dir=${MOCAPSIM_GLTF_VALIDATOR_DIR:-$PWD/target/gltf-validator}
if ! command -v npm > /dev/null; then
  echo "error: npm is not installed (the validator needs node and npm)" >&2
  exit 1
fi
if [ ! -f "$dir/node_modules/gltf-validator/package.json" ] \
  || ! grep -q "\"version\": \"$version\"" "$dir/node_modules/gltf-validator/package.json"; then
  mkdir -p "$dir"
  npm install --prefix "$dir" --no-audit --no-fund --no-save --silent "gltf-validator@$version" >&2
fi
echo "$dir"
