#!/usr/bin/env bash
# The README's Part II and III studies: REMUS 100 (on its dive and in waves), at sea,
# guidance laws. Writes docs/study-*.md, docs/remus-*.png and docs/sea-*.png. Usage: docs/studies.sh (from the repository root; a few minutes on
# 2 cores). docs/regenerate.sh calls it.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -q -p auvpf-cli
auvpf=target/release/auvpf
out=target/docs-studies
rm -rf "$out"
mkdir -p "$out"
pivot="python3 docs/pivot.py"
closed=eso-ntd-backstepping,backstepping,fuzzy-smc
# `auvpf compare` and `run` exit 1 when a run failed or surfaced (SPEC §14), which the sea
# studies report rather than stop at; any other code (2: bad input) still stops the script.
runs_or_failed() { "$@" || [ $? -eq 1 ]; }

# --- A real vehicle: REMUS 100 ---------------------------------------------------------
"$auvpf" compare remus-tanh --out "$out/remus" --plot >/dev/null 2>&1
cp "$out/remus/comparison.md" docs/study-remus-tanh.md
for f in path errors inputs actuators; do cp "$out/remus/plots/$f.png" "docs/remus-$f.png"; done
sea=(--set ocean.current.speed=0.2 --set ocean.current.elevation=3.141592653589793
     --set ocean.current.gm_sd=0.03 --set ocean.current.gm_tau=30
     --set ocean.waves.hs=1.0 --set ocean.waves.tp=6.0 --set sensors.preset=typical)
runs_or_failed "$auvpf" compare remus-tanh "${sea[@]}" --out "$out/remus-sea" >/dev/null 2>&1
cp "$out/remus-sea/comparison.md" docs/study-remus-sea.md

# --- REMUS 100 in waves (SPEC §14) -------------------------------------------------------
# A level line at 5 m and 10 m, JONSWAP H_s 1 m (T_p 6 s) and 2 m (T_p 8 s), head (β = π) and
# following (β = 0) seas, 20 components, no current, ideal sensors but for the pressure depth
# cell (the default under waves); 120 s from the line at 1.5 m/s, steady window from 60 s.
# Every case twice: with the waves' kinematics (SPEC §14, the default) and without them
# (SPEC §11's loads-only model). Cells: steady max |z_e| (m) / fin at its stop (share).
all4=eso-ntd-backstepping,backstepping,fuzzy-smc,pid-depth
line=(--set path.kind=line --set initial.x=0 --set duration=120 --set steady_after=60)
for depth in 5 10; do
  "$auvpf" sweep remus-tanh "${line[@]}" --set path.z0=$depth --set initial.z=$depth \
    --controllers "$all4" --out "$out/remus-waves-$depth-calm" -q 2>/dev/null
  for seastate in "1.0 6.0" "2.0 8.0"; do
    read -r hs tp <<< "$seastate"
    for kin in true false; do
      "$auvpf" sweep remus-tanh "${line[@]}" --set path.z0=$depth --set initial.z=$depth \
        --set ocean.waves.hs=$hs --set ocean.waves.tp=$tp --set ocean.waves.kinematics=$kin \
        --vary ocean.waves.heading=list:3.141592653589793,0 --controllers "$all4" \
        --out "$out/remus-waves-$depth-$hs-$kin" -q 2>/dev/null
    done
  done
done
python3 - "$out" > "$out/remus-waves.csv" <<'PY'
import csv, sys
out = sys.argv[1]
w = None
for depth in ("5", "10"):
    for r in csv.DictReader(open(f"{out}/remus-waves-{depth}-calm/runs.csv")):
        for kin in ("true", "false"):
            r = {"case": f"{depth} m, calm", "kinematics": kin, "ocean.waves.heading": "", **r}
            if w is None:
                w = csv.DictWriter(sys.stdout, fieldnames=list(r))
                w.writeheader()
            w.writerow({k: r.get(k, "") for k in w.fieldnames})
    for hs, tp in (("1.0", "6.0"), ("2.0", "8.0")):
        for kin in ("true", "false"):
            for r in csv.DictReader(open(f"{out}/remus-waves-{depth}-{hs}-{kin}/runs.csv")):
                seas = "head" if float(r["ocean.waves.heading"]) > 1 else "following"
                case = f"{depth} m, H_s {float(hs):g} m (T_p {float(tp):g} s), {seas}"
                r = {"case": case, "kinematics": kin, **r}
                if w is None:
                    w = csv.DictWriter(sys.stdout, fieldnames=list(r))
                    w.writeheader()
                w.writerow({k: r.get(k, "") for k in w.fieldnames})
PY
{ echo "**With the waves' kinematics** (SPEC §14): steady max |z_e| (m) / fin at its stop (share of samples)"; echo
  $pivot "$out/remus-waves.csv" case controller z_e.steady_max_abs saturation_delta --where=kinematics=true
  echo; echo "**Loads only** (SPEC §11, \`ocean.waves.kinematics = false\`): the same"; echo
  $pivot "$out/remus-waves.csv" case controller z_e.steady_max_abs saturation_delta --where=kinematics=false
} > docs/study-remus-waves.md

# --- At sea: each effect alone, then all together ---------------------------------------
for s in uncertain ocean-current ocean-waves ocean-sensors ocean-actuators ocean; do
  runs_or_failed "$auvpf" compare "$s" --out "$out/$s" >/dev/null 2>&1
done
python3 - "$out" > "$out/effects.csv" <<'PY'
import csv, sys
out = sys.argv[1]
names = ["uncertain", "ocean-current", "ocean-waves", "ocean-sensors", "ocean-actuators", "ocean"]
w = None
for n in names:
    for r in csv.DictReader(open(f"{out}/{n}/comparison.csv")):
        r = {"scenario": n, **r}
        if w is None:
            w = csv.DictWriter(sys.stdout, fieldnames=list(r))
            w.writeheader()
        w.writerow({k: r.get(k, "") for k in w.fieldnames})
PY
$pivot "$out/effects.csv" scenario controller z_e.steady_max_abs u_err.steady_max_abs > docs/study-sea-effects.md
cp "$out/ocean/comparison.md" docs/study-ocean.md

# Where accuracy breaks down: mean current speed x sensor-noise level, under `ocean`.
# (a) as `ocean` defines its sensors (7 Hz DVL with 0.1 s latency, 10 Hz depth, 50 Hz AHRS);
# (b) the same noise, biases and quanta, but every channel updated each sample without
#     latency, as if a navigation filter delivered them: it separates rates from noise.
speeds=ocean.current.speed=list:0,0.3,0.6,1.0
fast=(); for ch in x z theta u w q; do fast+=(--set "sensors.$ch.rate=1e6" --set "sensors.$ch.latency=0"); done
"$auvpf" sweep ocean --runs 1 --controllers "$closed" --vary "$speeds" \
  --vary sensors.noise_scale=list:0,0.5,1 --out "$out/sea-sweep" -q
"$auvpf" sweep ocean --runs 1 --controllers "$closed" "${fast[@]}" --vary "$speeds" \
  --vary sensors.noise_scale=list:0,0.5,1,1.5,2,3,5 --out "$out/sea-sweep-fast" -q
: > docs/study-sea-sweep.md
for run in sea-sweep sea-sweep-fast; do
  case $run in
    sea-sweep) echo "### (a) Sensors as in \`ocean\` (typical rates and latency)" ;;
    *) echo "### (b) The same noise, updated every sample without latency" ;;
  esac >> docs/study-sea-sweep.md
  for c in ${closed//,/ }; do
    { echo; echo "**$c**: steady max |z_e| (m)"; echo
      $pivot "$out/$run/runs.csv" ocean.current.speed sensors.noise_scale z_e.steady_max_abs --where=controller=$c
    } >> docs/study-sea-sweep.md
  done
  echo >> docs/study-sea-sweep.md
done
"$auvpf" plot "$out/sea-sweep-fast" --out "$out/sea-sweep-plots" >/dev/null 2>&1
cp "$out/sea-sweep-plots/scatter_z_e_steady_max_abs_vs_sensors_noise_scale.png" docs/sea-z_e-vs-noise.png
cp "$out/sea-sweep-plots/scatter_z_e_steady_max_abs_vs_ocean_current_speed.png" docs/sea-z_e-vs-current.png
runs_or_failed "$auvpf" compare ocean --controllers eso-ntd-backstepping --out "$out/ocean-c1" --plot >/dev/null 2>&1
cp "$out/ocean-c1/plots/inputs.png" docs/sea-ocean-inputs.png
# `ocean-waves` split into its two SPEC §14 effects: the orbital motion alone (geometric
# depth cell) and the pressure depth cell alone (loads-only waves).
runs_or_failed "$auvpf" compare ocean-waves --set sensors.z.kind=ideal --out "$out/ocean-waves-kinematics" >/dev/null 2>&1
runs_or_failed "$auvpf" compare ocean-waves --set ocean.waves.kinematics=false --out "$out/ocean-waves-pressure" >/dev/null 2>&1
runs_or_failed "$auvpf" compare ocean-waves --set ocean.waves.kinematics=false --set sensors.z.kind=ideal \
  --out "$out/ocean-waves-loads" >/dev/null 2>&1
python3 - "$out" > "$out/waves-split.csv" <<'PY'
import csv, sys
out = sys.argv[1]
w = None
for n, label in [("ocean-waves-loads", "loads only, geometric depth (SPEC §11)"),
                 ("ocean-waves-pressure", "loads only, pressure depth cell"),
                 ("ocean-waves-kinematics", "orbital motion, geometric depth"),
                 ("ocean-waves", "orbital motion and pressure cell (`ocean-waves`)")]:
    for r in csv.DictReader(open(f"{out}/{n}/comparison.csv")):
        r = {"waves": label, **r}
        if w is None:
            w = csv.DictWriter(sys.stdout, fieldnames=list(r))
            w.writeheader()
        w.writerow({k: r.get(k, "") for k in w.fieldnames})
PY
$pivot "$out/waves-split.csv" waves controller z_e.steady_max_abs u_err.steady_max_abs > docs/study-waves-split.md

# `ocean` retuned for its sensors (README "Does the paper's controller hold at sea?"): the
# observers, the differentiator and the gains of Controller 1 by CMA-ES, then the best gains
# on 40 fresh realisations of the current, the waves and every sensor's noise.
"$auvpf" tune ocean --controller eso-ntd-backstepping --objective z_e.steady_max_abs --budget 200 \
  --param controller.eso.omega1=0.5:40:log --param controller.eso.omega2=0.5:40:log \
  --param controller.eso.omega3=0.5:40:log --param controller.eso.omega4=0.1:20:log \
  --param controller.k1=0.2:20:log --param controller.k4=0.55:20:log \
  --param controller.ntd.r=1:1000:log --param controller.delta=2.78:44.5:log \
  --out "$out/ocean-tune" -q 2>/dev/null
runs_or_failed "$auvpf" run "$out/ocean-tune/best.toml" --out "$out/ocean-tuned" >/dev/null 2>&1
"$auvpf" sweep "$out/ocean-tune/best.toml" --runs 40 --vary ocean.current.seed=seq:101 \
  --vary ocean.waves.seed=seq:201 --vary sensors.seed=seq:301 --vary disturbance.seed=seq:401 \
  --seed 9 --out "$out/ocean-tuned-seeds" -q 2>/dev/null
"$auvpf" sweep "$out/ocean-tune/best.toml" --runs 1 --vary controller.guidance.kind=list:los,ilos,alos \
  --out "$out/ocean-tuned-guidance" -q 2>/dev/null
python3 - "$out" > docs/study-ocean-tune.md <<'PY'
import csv, json, sys, tomllib
out = sys.argv[1]
best = tomllib.load(open(f"{out}/ocean-tune/best.toml", "rb"))
c = best["controller"]
keys = [("eso.omega1", c["eso"]["omega1"]), ("eso.omega2", c["eso"]["omega2"]),
        ("eso.omega3", c["eso"]["omega3"]), ("eso.omega4", c["eso"]["omega4"]),
        ("k1", c["k1"]), ("k4", c["k4"]), ("ntd.r", c["ntd"]["r"]), ("delta", c["delta"])]
print("**`ocean` tuned** (`auvpf tune ocean --controller eso-ntd-backstepping --objective "
      "z_e.steady_max_abs --budget 200`, the command in docs/studies.sh)\n")
print("| key | tuned |\n|---|---:|")
for k, v in keys:
    print(f"| controller.{k} | {v:.3g} |")
s = json.load(open(f"{out}/ocean-tuned/summary.json"))
m = s["metrics"]
st = m["settling_time_z_e"]
settles = f"enters the 5 cm band for good at t = {st:.0f} s" if st is not None else \
    "does not stay within 5 cm of the path by the end of the run"
print(f"\nThe tuned run: status {s['status']}, steady max |z_e| {m['z_e']['steady_max_abs']:.3g} m, "
      f"pitch torque saturated {m['saturation_F_q']:.3g} of the time; the error {settles}.")
rows = list(csv.DictReader(open(f"{out}/ocean-tuned-seeds/runs.csv")))
ok = sorted(float(r["z_e.steady_max_abs"]) for r in rows if r["status"] == "ok")
if ok:
    median = ok[len(ok) // 2] if len(ok) % 2 else 0.5 * (ok[len(ok) // 2 - 1] + ok[len(ok) // 2])
    spread = f"steady max |z_e| {ok[0]:.3g} – {ok[-1]:.3g} m, median {median:.3g} m"
else:
    spread = "none finished"
print(f"\nOn 40 fresh realisations (current, waves, sensor and Eq. 35 seeds): {len(ok)} of "
      f"{len(rows)} finished; {spread}.")
laws = []
for r in csv.DictReader(open(f"{out}/ocean-tuned-guidance/runs.csv")):
    v = f"{float(r['z_e.steady_max_abs']):.3g} m" if r["status"] == "ok" else r["status"]
    laws.append(f"{r['controller.guidance.kind']} {v}")
print(f"\nThe tuned gains under each guidance law (steady max |z_e|): {', '.join(laws)}.")
PY

# --- Guidance laws for a sea with currents ------------------------------------------------
# A constant 0.2 m/s upward current on the nominal plant without other disturbances, so
# the current is the only cause of an offset; 300 s, steady window from 200 s.
current=(--set disturbance.kind=none --set ocean.current.speed=0.2
         --set ocean.current.elevation=1.5707963267948966 --set duration=300 --set steady_after=200)
for k in m11 m22 m33 d11 d33 L; do current+=(--set "plant.scale.$k=1"); done
"$auvpf" sweep uncertain --runs 1 --controllers "$closed" \
  --vary controller.guidance.kind=list:los,ilos,alos "${current[@]}" --out "$out/guidance-current" -q
"$auvpf" sweep ocean-current --runs 1 --controllers "$closed" \
  --vary controller.guidance.kind=list:los,ilos,alos --out "$out/guidance-ocean" -q
"$auvpf" sweep ocean --runs 1 --controllers "$closed" \
  --vary controller.guidance.kind=list:los,ilos,alos --out "$out/guidance-ocean-all" -q
{ echo "**Constant vertical current** (0.2 m/s upward, nominal plant): steady max |z_e| (m) / settling time (s)"; echo
  $pivot "$out/guidance-current/runs.csv" controller.guidance.kind controller z_e.steady_max_abs settling_time_z_e
  echo; echo "**\`ocean-current\`** (\`uncertain\` with a 0.3 m/s head current and gusts): steady max |z_e| (m) / settling time (s)"; echo
  $pivot "$out/guidance-ocean/runs.csv" controller.guidance.kind controller z_e.steady_max_abs settling_time_z_e
  echo; echo "**\`ocean\`** (every sea effect, typical sensors, Table 4 gains): steady max |z_e| (m) / settling time (s)"; echo
  $pivot "$out/guidance-ocean-all/runs.csv" controller.guidance.kind controller z_e.steady_max_abs settling_time_z_e
} > docs/study-guidance.md
echo "regenerated docs/study-*.md, docs/remus-*.png and docs/sea-*.png"
