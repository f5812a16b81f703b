#!/usr/bin/env bash
# The tunnel's instrument on a 3D run (docs/video_bursts.md): runs scenes/laser_sheet_3d.toml with
# its laser sheet 1 D thick, and the same run with a sheet as thick as the box (7.5 D: every grain
# lit whole, the camera's limit of a thick sheet); on each, the video pipeline (the jump scaled by
# frame area, the tunnel's 70 pixels as they are, and jumps of one and two grain images) and the correlation of the white-pixel count
# with the run's flux q at the same times, sample by sample and in blocks of 0.2 s, over the whole
# run and after its first second (the trigger's transient). About 2.5 CPU-minutes a run.
# Usage: tools/video/laser_sheet_demo.sh [BUILD_DIR]   (from the project's root; BUILD_DIR: build)
set -euo pipefail
build=${1:-build}
mkdir -p build/scenes
sed 's|^laser_sheet_thickness_D = 1.0|laser_sheet_thickness_D = 7.5|; s|build/scenes/laser_sheet_3d"|build/scenes/laser_sheet_3d_thick"|' \
  scenes/laser_sheet_3d.toml > build/scenes/laser_sheet_3d_thick.toml

# Pearson's r of white pixels (bursts.series.tsv, column 3) against q (series.tsv, column 7), both
# sampled at the frames' steps (series_interval_s = laser_sheet_interval_s), from time `from` on,
# in blocks of `block` samples (1: sample by sample).
correlate() {
  awk -F'\t' -v from="$2" -v block="$3" '
    FNR == 1 { file++ }
    /^#/ || $1 == "sample" { next }
    file == 1 { q[n1++] = $7; t[n1 - 1] = $1; next }
    file == 2 { w[n2++] = $3 }
    END {
      n = n1 < n2 ? n1 : n2; m = 0; k0 = -1
      for (k = 0; k < n; k++) if (t[k] >= from) { if (k0 < 0) k0 = k }
      for (b = k0; b + block <= n; b += block) {
        x = 0; y = 0
        for (k = b; k < b + block; k++) { x += w[k] / block; y += q[k] / block }
        sx += x; sy += y; sxx += x*x; syy += y*y; sxy += x*y; m++
      }
      vx = sxx - sx*sx/m; vy = syy - sy*sy/m
      printf "  from t = %g s, blocks of %d samples: %d values, mean white pixels %.1f, mean q %.4g kg/(m s), r = %.3f\n", from, block, m, sx/m, sy/m, (sxy - sx*sy/m) / sqrt(vx*vy)
    }' "$1/series.tsv" "$1/bursts.series.tsv"
}

for scene in scenes/laser_sheet_3d.toml build/scenes/laser_sheet_3d_thick.toml; do
  out=build/scenes/$(basename "$scene" .toml)
  if [ ! -f "$out/final.h5" ]; then
    "$build/saltation" "$scene" --overwrite
  fi
  echo "## $out"
  "$build/bin/video_bursts" "$out/laser_sheet" --out "$out/bursts.tsv"
  "$build/bin/video_bursts" "$out/laser_sheet" --jump-frame-pixels 0 --out "$out/bursts_70px.tsv"
  # A grain of D_mean at 0.2 D a pixel lights pi 2.5^2 = 20 pixels: jumps of one and two grains.
  for jump in 20 40; do
    echo "# --jump $jump --jump-frame-pixels 0:"
    "$build/bin/video_bursts" "$out/laser_sheet" --jump-frame-pixels 0 --jump "$jump" --out "$out/bursts_${jump}px.tsv" | sed -n 3,4p
  done
  echo "# white pixels against the flux q of the same run"
  for from in 0 1; do
    for block in 1 5; do correlate "$out" "$from" "$block"; done
  done
done
