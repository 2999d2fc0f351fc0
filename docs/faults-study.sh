#!/usr/bin/env bash
# SPEC §16 campaign: every fault kind × onset time × seed on REMUS 100 and the paper
# vehicle, for Controller 1 (eso-ntd-backstepping) and pid-depth, each watched by the
# supervisor; plus fault-free supervised runs for the false-abort count; and in 3-D (SPEC
# §17) the 6-DOF REMUS 100 on the helix, Controller 1 and pid-depth-heading, with the four
# fault-remus3d-* kinds (rudder jam, stern-plane jam, DVL loss, heading dropout). Writes
# docs/faults-study.md (the README's "Supervision and faults" table) and
# docs/fault-remus-sensor-dropout-path.png (its figure).
#
#   docs/faults-study.sh [AUVPF_BINARY]      (default target/release/auvpf)
#
# Runs: 2 vehicles × 8 kinds × 6 onsets × 3 seeds × 2 controllers = 576 faulty runs, and
# 2 vehicles × 30 seeds × 2 controllers = 120 fault-free runs: 696 in all, plus the 72
# sensor_freeze runs again with the freeze check off (about a minute on 2 cores). The seeds are the sensors' (noise, bias) and the fault's own (spikes).
# In 3-D: 4 kinds × 6 onsets × 3 seeds × 2 controllers = 144 faulty runs and 30 seeds ×
# 2 controllers = 60 fault-free runs of 120 s (a few minutes more).
#
# Outcome of a run, from its summary.json (the supervisor section holds the true state's
# excursions before and after the abort):
#   lost        the run diverged, or before any abort the true state left the
#               supervisor's envelope by more than the tolerance (depth ± 0.5 m, pitch
#               + 0.05 rad: the supervisor sees a 10 Hz depth cell and a 50 Hz AHRS with
#               noise, so it may trigger a sample after the truth crossed), or after the
#               abort the true depth went deeper than depth_max + 5 m (the ascent failed);
#   safe abort  the supervisor aborted and the vehicle was not lost;
#   survived    no abort, not lost (degraded spells allowed);
#   false abort an abort on a fault-free run.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${1:-target/release/auvpf}
OUT=$(mktemp -d "${TMPDIR:-/tmp}/faults-study.XXXXXX")
trap 'rm -rf "$OUT"' EXIT
KINDS="sensor-dropout sensor-freeze sensor-spike dvl-bottom-lock-lost fin-jam fin-loss thrust-loss current-step"
KINDS3D="rudder-jam stern-jam dvl-bottom-lock-lost heading-dropout"
CONTROLLERS=eso-ntd-backstepping,pid-depth
common=(--controllers "$CONTROLLERS" --keep-trajectories --every 1000000 -q)
for v in remus paper; do
  for k in $KINDS; do
    extra=()
    # The built-in DVL outage ends at 33 s; the campaign keeps bottom lock lost to the end.
    [ "$k" = dvl-bottom-lock-lost ] && extra=(--set faults.0.until=1000)
    "$BIN" sweep "fault-$v-$k" "${extra[@]}" --runs 3 \
      --vary faults.0.at=list:15,25,35,45,55,65 \
      --vary sensors.seed=seq:1 --vary faults.0.seed=seq:1 \
      "${common[@]}" --out "$OUT/$v-$k"
  done
  # The stuck pitch reading again with the freeze check off: what it buys.
  "$BIN" sweep "fault-$v-sensor-freeze" --set supervisor.freeze_pitch=1e9 \
    --set supervisor.freeze_depth=1e9 --runs 3 \
    --vary faults.0.at=list:15,25,35,45,55,65 \
    --vary sensors.seed=seq:1 --vary faults.0.seed=seq:1 \
    "${common[@]}" --out "$OUT/$v-freeze-off"
  # Fault-free: the same supervised scenario with its fault after the end of the run.
  "$BIN" sweep "fault-$v-fin-loss" --set faults.0.at=1000 --runs 30 \
    --vary sensors.seed=seq:1 "${common[@]}" --out "$OUT/$v-none"
done
# 3-D: the 6-DOF REMUS 100 on the helix, the DVL loss and the heading dropout kept to the
# end (the built-in ones end 3 s after their onset). Fault-free: the heading-dropout
# scenario (typical sensors) with its fault after the end.
common3d=(--controllers eso-ntd-backstepping,pid-depth-heading --keep-trajectories --every 1000000 -q)
for k in $KINDS3D; do
  extra=()
  case $k in dvl-bottom-lock-lost|heading-dropout) extra=(--set faults.0.until=1000);; esac
  "$BIN" sweep "fault-remus3d-$k" "${extra[@]}" --runs 3 \
    --vary faults.0.at=list:15,25,35,45,55,65 \
    --vary sensors.seed=seq:1 --vary faults.0.seed=seq:1 \
    "${common3d[@]}" --out "$OUT/remus3d-$k"
done
"$BIN" sweep fault-remus3d-heading-dropout --set faults.0.at=1000 --set faults.0.until=1001 \
  --runs 30 --vary sensors.seed=seq:1 "${common3d[@]}" --out "$OUT/remus3d-none"
python3 - "$OUT" "$KINDS" "$KINDS3D" > docs/faults-study.md <<'EOF'
import glob, json, os, sys
out, kinds, kinds3d = sys.argv[1], sys.argv[2].split(), sys.argv[3].split()
TOL_Z, TOL_P, ASCENT = 0.5, 0.05, 5.0

def outcome(d):
    s = d["supervisor"]
    zmin, zmax, pmax = s["envelope"]
    lost = (
        d["status"] == "failed"
        or s["max_depth"] > zmax + TOL_Z
        or s["min_depth"] < zmin - TOL_Z
        or s["max_abs_pitch"] > pmax + TOL_P
        or (s["max_depth_after_abort"] or 0.0) > zmax + ASCENT
    )
    if lost:
        return "lost"
    return "abort" if s["abort_t"] is not None else "survived"

rows, lost_runs, totals = [], [], {}
for v, vehicle, ks in [("remus", "REMUS 100", kinds), ("paper", "paper vehicle", kinds),
                       ("remus3d", "REMUS 100 6-DOF (helix)", kinds3d)]:
    for k in ks + ["none"]:
        counts = {}
        for f in sorted(glob.glob(f"{out}/{v}-{k}/runs/*/summary.json")):
            d = json.load(open(f))
            c = d["controller"]
            o = outcome(d)
            n = counts.setdefault(c, {"runs": 0, "survived": 0, "abort": 0, "lost": 0})
            n["runs"] += 1
            n[o] += 1
            t = totals.setdefault((v == "remus3d", c, k == "none"), {"runs": 0, "survived": 0, "abort": 0, "lost": 0})
            t["runs"] += 1
            t[o] += 1
            if o == "lost":
                s = d["supervisor"]
                at = d["faults"][0]["at"] if d["faults"] else None
                lost_runs.append((vehicle, k, c, at, s))
        for c in sorted(counts):
            rows.append((vehicle, k.replace("-", "_") if k != "none" else "(fault-free)", c, counts[c]))

print("# Supervision and faults: the campaign (SPEC §16)\n")
print("Generated by `docs/faults-study.sh`. Onsets 15, 25, 35, 45, 55, 65 s × 3 seeds per fault")
print("kind and controller; fault-free: 30 seeds. Lost: the truth left the supervisor's envelope")
print(f"(depth ± {TOL_Z} m, pitch + {TOL_P} rad) before an abort, or sank below depth_max + {ASCENT} m")
print("after it, or the run diverged. False abort: an abort on a fault-free run.\n")
print("| vehicle | fault | controller | runs | survived | safe abort | lost |")
print("|---|---|---|---:|---:|---:|---:|")
for vehicle, k, c, n in rows:
    print(f"| {vehicle} | {k} | {c} | {n['runs']} | {n['survived']} | {n['abort']} | {n['lost']} |")
for three_d, title in [(False, "Totals"), (True, "Totals in 3-D (6-DOF REMUS 100 on the helix)")]:
    print(f"\n## {title}\n")
    print("| controller | faulty runs | survived | safe abort | lost | fault-free runs | false aborts |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for c in sorted({c for d3, c, _ in totals if d3 == three_d}):
        f, z = totals.get((three_d, c, False)), totals.get((three_d, c, True))
        print(f"| {c} | {f['runs']} | {f['survived']} | {f['abort']} | {f['lost']} | {z['runs']} | {z['abort']} |")
n_all = sum(t["runs"] for t in totals.values())
print(f"\n{n_all} runs in all.\n")
off = [outcome(json.load(open(f))) for f in glob.glob(f"{out}/*-freeze-off/runs/*/summary.json")]
print(f"With the freeze check off (`--set supervisor.freeze_pitch=1e9 --set supervisor.freeze_depth=1e9`), "
      f"{off.count('lost')} of the {len(off)} sensor_freeze runs are lost.\n")
if lost_runs:
    print("## Lost runs\n")
    print("| vehicle | fault | controller | onset, s | max depth before abort, m | max abs pitch before abort, rad | abort |")
    print("|---|---|---|---:|---:|---:|---|")
    for vehicle, k, c, at, s in lost_runs:
        print(f"| {vehicle} | {k} | {c} | {at} | {s['max_depth']:.2f} | {s['max_abs_pitch']:.2f} | {s['abort_reason'] or '—'} |")
EOF
# The figure: the depth cell falls silent at 30 s; degraded at 31 s, abort at 35 s, and
# the positively buoyant REMUS comes up with its propeller off and its planes nose-up.
"$BIN" run fault-remus-sensor-dropout --out "$OUT/figure" -q 2>/dev/null || true
"$BIN" plot "$OUT/figure" --out "$OUT/figure/plots" >/dev/null
cp "$OUT/figure/plots/path.png" docs/fault-remus-sensor-dropout-path.png
echo "wrote docs/faults-study.md, docs/fault-remus-sensor-dropout-path.png"
