#!/usr/bin/env bash
# The measurements a GPU machine is for, in one run (BENCHMARKS.md, "How to run"): the
# adapter, the WCSPH dam break's step at 1M, 4M and 10M particles with its per-pass times and the
# renderer at 1280x720, DFSPH's and PBF's steps on the large dam break at 1M, and the
# workgroup-size sweep at 1M. It uses a tamshy binary built
# elsewhere (`cargo build --release`, carried as target/release/tamshy), since the GPU machine
# may have neither the toolchain nor the crates. Results, as text and JSON, go to $OUT.
#   OUT=dir SIZES="1000000 4000000 10000000" SWEEP=64,128,256,512 bash benches/gpu_session.sh
set -euo pipefail

bin=${TAMSHY:-target/release/tamshy}
out=${OUT:-target/gpu-session}
sizes=${SIZES:-1000000 4000000 10000000}
sweep=${SWEEP:-64,128,256,512}
steps=${STEPS:-50}
mkdir -p "$out"

"$bin" adapters | tee "$out/adapters.txt"
for n in $sizes; do
    "$bin" bench-step --particles "$n" --steps "$steps" --batches 7 --render --json "$out/step_$n.json" \
        | tee "$out/step_$n.txt"
done
first=${sizes%% *}
# The incompressible solvers on the large dam break at the first size: their steps cost more
# (solve loops), and are several times longer (BENCHMARKS.md, "Pressure solvers").
"$bin" bench-step dam_break_large --particles "$first" --steps "$steps" --batches 7 \
    --json "$out/dfsph_$first.json" | tee "$out/dfsph_$first.txt"
"$bin" bench-step benches/scenes/dam_break_large_pbf.toml --particles "$first" --steps "$steps" --batches 7 \
    --json "$out/pbf_$first.json" | tee "$out/pbf_$first.txt"
"$bin" bench-step --particles "$first" --steps "$steps" --batches 7 --workgroup-sweep "$sweep" \
    --json "$out/sweep_$first.json" | tee "$out/sweep_$first.txt"
