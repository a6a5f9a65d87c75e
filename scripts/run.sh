#!/usr/bin/env bash
# The main job: installs what is missing and builds (scripts/setup.sh), generates the default
# decorated limb, renders it, and scores its labels against themselves (a smoke test of the
# evaluation: ER 0, accuracy 1). Outputs go to out/ (or $OUT_DIR).
#   out/default.pcd  the synthetic "arm" limb, fields x y z label (ground truth)
#   out/default.png  front and back views, background grey, decoration parts in colour
# Until the segmentation pipeline exists, the evaluation compares the ground truth with itself.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh
build_dir=${BUILD_DIR:-build}
out_dir=${OUT_DIR:-out}
mkdir -p "$out_dir"

"$build_dir/pcl_decoration_synth" "$out_dir/default.pcd" --preset arm
bash scripts/with_display.sh "$build_dir/pcl_decoration_render" "$out_dir/default.pcd" "$out_dir/default.png"
"$build_dir/pcl_decoration_evaluate" "$out_dir/default.pcd" "$out_dir/default.pcd"
