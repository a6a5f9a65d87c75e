#!/usr/bin/env bash
# The main job: installs what is missing and builds (scripts/setup.sh), generates the default
# decorated limb, renders it, segments it with the default method (refined: template, base
# surface, height refinement), scores the result against the ground truth and renders it.
# Outputs go to out/ (or $OUT_DIR).
#   out/default.pcd    the synthetic "arm" limb, fields x y z label (ground truth)
#   out/default.png    front and back views of the ground truth, decoration parts in colour
#   out/segmented.pcd  the segmentation, x y z label (0 background, 1..K parts, largest first)
#   out/segmented.png  front and back views of the segmentation
# The segmentation's last stdout line is the JSON score (ER, IoU, ... against the truth).
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh
build_dir=${BUILD_DIR:-build}
out_dir=${OUT_DIR:-out}
mkdir -p "$out_dir"

"$build_dir/pcl_decoration_synth" "$out_dir/default.pcd" --preset arm
bash scripts/with_display.sh "$build_dir/pcl_decoration_render" "$out_dir/default.pcd" "$out_dir/default.png"
bash scripts/with_display.sh "$build_dir/pcl_decoration_segment" "$out_dir/default.pcd" "$out_dir/segmented.pcd" \
  --evaluate --render "$out_dir/segmented.png"
