#!/usr/bin/env bash
# Installs the built project into a scratch prefix, then configures, builds and runs an outside
# project (test/consumer) that finds it with find_package(pcl_decoration) and links
# pcl_decoration::pcl_decoration; checks that the core library needs no VTK library and that the
# installed programs run from the prefix without LD_LIBRARY_PATH (their RPATH).
set -euo pipefail
build_dir=$1
source_dir=$2
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
cmake --install "$build_dir" --prefix "$scratch/prefix" >/dev/null
cmake -S "$source_dir/test/consumer" -B "$scratch/build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$scratch/prefix" >/dev/null
cmake --build "$scratch/build" -j 2 >/dev/null
LD_LIBRARY_PATH="$scratch/prefix/lib:$scratch/prefix/lib/x86_64-linux-gnu:${LD_LIBRARY_PATH:-}" \
  "$scratch/build/consumer"
core=$(find "$scratch/prefix" -name 'libpcl_decoration.so.0' | head -1)
if [ -z "$core" ]; then echo "install: libpcl_decoration.so.0 not installed" >&2; exit 1; fi
if readelf -d "$core" | grep NEEDED | grep -i vtk; then
  echo "install: the core library needs VTK" >&2
  exit 1
fi
env -u LD_LIBRARY_PATH "$scratch/prefix/bin/pcl_decoration_synth" "$scratch/arm.pcd" --points 8000 >/dev/null
env -u LD_LIBRARY_PATH "$scratch/prefix/bin/pcl_decoration_segment" "$scratch/arm.pcd" "$scratch/out.ply" >/dev/null
echo "install: consumer ran; the core library needs no VTK; the installed tools run from the prefix"
