#!/usr/bin/env bash
# Installs the built project into a scratch prefix and runs test/python/test_module.py with the
# module found as Debian's python3 finds an installed one, PYTHONPATH=PREFIX/lib/python3/dist-packages
# (no LD_LIBRARY_PATH: the module's RPATH finds the installed libraries).
#   python_module_test.sh BUILD_DIR SOURCE_DIR PYTHON
set -euo pipefail
build_dir=$1
source_dir=$2
python=$3
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
cmake --install "$build_dir" --prefix "$scratch/prefix" >/dev/null
mkdir "$scratch/work"
env -u LD_LIBRARY_PATH PYTHONPATH="$scratch/prefix/lib/python3/dist-packages" PYTHONDONTWRITEBYTECODE=1 \
  "$python" "$source_dir/test/python/test_module.py" "$scratch/prefix" "$scratch/work" "$source_dir"
