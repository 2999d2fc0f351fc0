"""The FMI importers' side of scripts/fmu-check.sh (issue 26).

  python fmu_check.py master CONTROLLER.fmu PLANT.fmu OUT.csv EVERY [KEY=VALUE@T]
      A co-simulation master over FMPy's API: instantiates both FMUs, connects them by
      name (the plant's outputs x ... q into the controller's inputs, the controller's
      outputs F_u, F_q, ... into the plant's inputs; for a 3-D scenario the 12 states
      x y z phi theta psi u v w p q r and the fin commands n_cmd, delta_cmd,
      delta_r_cmd) and steps them with h = T, the
      controller first (Gauss-Seidel order, see below), writing every EVERY-th sample.
      With KEY=VALUE@T, sets the controller's tunable parameter KEY to VALUE between
      the steps that end and start at t = T (issue 26): the sample at T is the first
      to use it.
  python fmu_check.py errors CONTROLLER.fmu
      FMPy sees fmi2Error for a bad parameter and a non-finite input.
  python fmu_check.py compare TRAJECTORY.csv A.csv [B.csv ...]
      Each CSV's columns against `auvpf run`'s trajectory.csv at the same t: prints the
      largest difference per file and fails above 1e-9 (absolute, or relative to the
      value's magnitude when it is above 1).
  python fmu_check.py exact REFERENCE.csv A.csv
      Every shared column of A equals REFERENCE's at every row, bit for bit (a retuned
      run against `auvpf-fmu --reference`, the in-process run retuned at that sample; a
      3-D co-simulation recorded at every communication point against `auvpf run
      --every 1`'s trajectory.csv).

Why the controller steps first. `auvpf run` (run.rs, Stepper::step) measures the state
at t_k, computes the command from it and integrates the plant from t_k to t_{k+1} with
that command held. The controller FMU computes its command in fmi2DoStep(t_k, T) from
the inputs set at t_k, so a master that (1) gets the plant's state at t_k, (2) sets it
into the controller and steps the controller, (3) sets the controller's commands into
the plant and steps the plant, does the same arithmetic in the same order. A Jacobi
master (both step from the values of the previous communication point) would apply
each command one sample late.
"""

import math
import shutil
import sys

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

class Slave:
    """One FMU instance, initialised, with its variables by name."""

    def __init__(self, path, name):
        self.md = read_model_description(path, validate=True)
        self.dir = extract(path)
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.fmu.instantiate()
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.causality = {v.name: v.causality for v in self.md.modelVariables}

    def start(self):
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def names(self, causality):
        return [v.name for v in self.md.modelVariables if v.causality == causality]

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)  # extract() made it


def master(controller, plant, out, every, tune=None):
    c, p = Slave(controller, "controller"), Slave(plant, "plant")
    c.start()
    p.start()
    exp = c.md.defaultExperiment
    dt, stop = float(exp.stepSize), float(exp.stopTime)
    n = round(stop / dt)
    tune_at = None
    if tune is not None:
        key, rest = tune.split("=", 1)
        value, at = rest.split("@", 1)
        var = next(v for v in c.md.modelVariables if v.name == key)
        if (var.causality, var.variability) != ("parameter", "tunable"):
            sys.exit(f"error: {key} is {var.causality}/{var.variability}, not a tunable parameter")
        tune_at, tune_vr, tune_value = round(float(at) / dt), var.valueReference, float(value)
    commands = p.names("input")  # F_u, F_q (and n_cmd, delta_cmd); 3-D: the fins'
    STATE = c.names("input")  # x, z, theta, u, w, q; 3-D: the 12 states
    assert all(c.causality[x] == "output" for x in commands), commands
    assert all(p.causality[x] == "output" for x in STATE), STATE
    state_out = [p.vr[x] for x in STATE]
    state_in = [c.vr[x] for x in STATE]
    cmd_out = [c.vr[x] for x in commands]
    cmd_in = [p.vr[x] for x in commands]
    plant_rest = [x for x in p.names("output") if x not in STATE]
    telemetry = [x for x in c.names("output") if x not in commands]
    rec_plant = [p.vr[x] for x in plant_rest]
    rec_ctrl = [c.vr[x] for x in telemetry]
    header = ["t"] + STATE + plant_rest + commands + telemetry
    with open(out, "w") as f:
        f.write(",".join(header) + "\n")
        for k in range(n + 1):
            t = k * dt
            if k == tune_at:
                c.fmu.setReal([tune_vr], [tune_value])
                print(f"fmpy master: {key} = {tune_value!r} set before the step at t = {t} s")
            state = p.fmu.getReal(state_out)
            c.fmu.setReal(state_in, state)
            c.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=dt)
            cmd = c.fmu.getReal(cmd_out)
            p.fmu.setReal(cmd_in, cmd)
            if k % every == 0:
                row = [t] + state + p.fmu.getReal(rec_plant) + cmd + c.fmu.getReal(rec_ctrl)
                f.write(",".join(repr(v) for v in row) + "\n")
            if k < n:
                p.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=dt)
    c.close()
    p.close()
    print(f"fmpy master: {n + 1} samples of T = {dt} s, {len(header)} columns -> {out}")


def errors(controller):
    c = Slave(controller, "errors")
    key = "controller.eso.omega1"
    if key not in c.vr:
        key = next(n for n, k in c.causality.items() if k == "parameter")
    for vr, value, what in [(c.vr[key], -1.0, key)]:
        try:
            c.fmu.setReal([vr], [value])
        except Exception as e:  # FMPy raises on fmi2Error
            print(f"fmpy: parameter {what} = {value} refused: {e}")
        else:
            sys.exit(f"error: {what} = {value} was accepted")
    c.start()
    try:
        c.fmu.setReal([c.vr["w"]], [math.nan])
    except Exception as e:
        print(f"fmpy: input w = NaN refused: {e}")
    else:
        sys.exit("error: a NaN input was accepted")
    c.close()


def read(path):
    with open(path) as f:
        cols = f.readline().strip().split(",")
        rows = [[float(v) for v in line.split(",")] for line in f if line.strip()]
    return cols, rows


def compare(reference, others):
    rcols, rrows = read(reference)
    by_t = {row[0]: row for row in rrows}
    worst_all = 0.0
    for path in others:
        cols, rows = read(path)
        shared = [c for c in cols if c in rcols and c != "t"]
        ri = [rcols.index(c) for c in shared]
        oi = [cols.index(c) for c in shared]
        worst, where, exact, total = 0.0, None, 0, 0
        for row in rows:
            ref = by_t.get(row[0])
            if ref is None:
                sys.exit(f"error: {path}: t = {row[0]} is not a row of {reference}")
            for name, i, j in zip(shared, ri, oi):
                a, b = row[j], ref[i]
                total += 1
                if a == b or (math.isnan(a) and math.isnan(b)):
                    exact += 1
                    continue
                d = abs(a - b) / max(1.0, abs(b))
                if not d <= worst:
                    worst, where = d, (name, row[0], a, b)
        if len(rows) != len(rrows):
            sys.exit(f"error: {path} has {len(rows)} rows, {reference} {len(rrows)}")
        print(
            f"{path}: {len(rows)} rows x {len(shared)} columns ({', '.join(shared)}): "
            f"{exact} of {total} values bit for bit, largest difference {worst:.3g}"
            + (f" ({where[0]} at t = {where[1]}: {where[2]!r} vs {where[3]!r})" if where else "")
        )
        worst_all = max(worst_all, worst)
    if not worst_all <= 1e-9:
        sys.exit(f"error: the co-simulation differs from auvpf run by {worst_all:.3g} > 1e-9")


def exact(reference, other):
    rcols, rrows = read(reference)
    cols, rows = read(other)
    shared = [c for c in rcols if c in cols]
    if len(rows) != len(rrows) or len(shared) < 9:
        sys.exit(f"error: {other}: {len(rows)} rows, {shared}; {reference}: {len(rrows)} rows")
    for r, o in zip(rrows, rows):
        for name in shared:
            a, b = o[cols.index(name)], r[rcols.index(name)]
            if a != b:
                sys.exit(f"error: {other}: {name} at t = {r[0]} is {a!r}, the reference {b!r}")
    print(f"{other}: {len(rows)} rows x {len(shared)} columns ({', '.join(shared)}): "
          f"{len(rows) * len(shared)} values equal {reference} bit for bit")


if __name__ == "__main__":
    cmd = sys.argv[1] if len(sys.argv) > 1 else ""
    if cmd == "master" and len(sys.argv) in (6, 7):
        master(sys.argv[2], sys.argv[3], sys.argv[4], int(sys.argv[5]), *sys.argv[6:])
    elif cmd == "exact" and len(sys.argv) == 4:
        exact(sys.argv[2], sys.argv[3])
    elif cmd == "errors" and len(sys.argv) == 3:
        errors(sys.argv[2])
    elif cmd == "compare" and len(sys.argv) >= 4:
        compare(sys.argv[2], sys.argv[3:])
    else:
        sys.exit(__doc__)
