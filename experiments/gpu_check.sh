#!/usr/bin/env bash
# The accelerator check: on a machine with a GPU, the batched evaluation at
# P = 1024 to 65,536 against the C engine (up to 4096 members on the host's cores), then a short
# optimisation of the default config, in well under 5 minutes; one JSON to compare with the CPU
# figures in docs/performance.md.
#
# Usage: bash experiments/gpu_check.sh [OUT_DIR]          (default runs/gpu_check; $OUT on a lent machine)
# Env:   GPU_CHECK_POPS=1024,4096,16384,65536  GPU_CHECK_NATIVE_MAX=4096  GPU_CHECK_RUN_POP=4096
#        GPU_CHECK_RUN_GENS=5   (small values test the script on a CPU: tests/test_gpu_check.py)
set -euo pipefail
if [[ ${1:-} == -h || ${1:-} == --help ]]; then sed -n "2,/^set /p" "$0" | sed "\$d; s/^# \{0,1\}//"; exit 0; fi
cd "$(dirname "$0")/.."
out=${1:-${OUT:-runs/gpu_check}}
mkdir -p "$out"
py=${PYTHON:-.venv/bin/python}
pops=${GPU_CHECK_POPS:-1024,4096,16384,65536}
native_max=${GPU_CHECK_NATIVE_MAX:-4096}
run_pop=${GPU_CHECK_RUN_POP:-4096}
run_gens=${GPU_CHECK_RUN_GENS:-5}

"$py" -c "import jax, json; print(json.dumps({'devices': [str(d) for d in jax.devices()]}))" > "$out/devices.json"
"$py" -m swing_mjx bench configs/paper.toml --quick --json --pops "$pops" --native-max "$native_max" \
    > "$out/bench.json" 2> "$out/bench.log"
start=$(date +%s.%N)
"$py" -m swing_mjx optimise configs/paper.toml --json --out "$out/run" --force \
    --set optimiser.population="$run_pop" --set optimiser.generations="$run_gens" \
    --set optimiser.plateau_generations=0 > "$out/run.json" 2> "$out/run.log"
end=$(date +%s.%N)
"$py" - "$out" "$start" "$end" <<'PY'
import json, sys
out, start, end = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
bench = json.load(open(f"{out}/bench.json"))
run = json.load(open(f"{out}/run.json"))
summary = {
    "devices": json.load(open(f"{out}/devices.json"))["devices"],
    "mjx_swings_per_s": {str(r["population"]): r["swings_per_s"] for r in bench["mjx"]},
    "native_swings_per_s": {str(r["population"]): r["swings_per_s"] for r in bench["native"]},
    "ratio_mjx_over_native": bench["ratio_mjx_over_native"],
    "compile_s": bench["compile"],
    "optimise": {"population": run["population"], "generations": run["generations_run"],
                 "wall_s": end - start, "best_fitness": run["fitness"]},
}
json.dump(summary, open(f"{out}/gpu_check.json", "w"), indent=2)
print(json.dumps(summary, indent=2))
PY
