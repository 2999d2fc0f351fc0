#!/usr/bin/env bash
# Instructions per sample of a whole process by function and by kind of instruction
# (callgrind --dump-instr=yes, each instruction's count joined with `objdump -d` of the
# same binary; glibc's code is counted by function only), for the README's budget of
# `floor simulate 1` against `floor fused 1` (issue 31):
#   scripts/instruction-mix.sh SAMPLES BIN [ARGS ...]
# e.g. scripts/instruction-mix.sh 150001 target/release/examples/floor simulate 1
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: $0 SAMPLES BIN [ARGS ...]" >&2; exit 2; }
command -v valgrind >/dev/null || { echo "needs valgrind" >&2; exit 1; }
N=$1; shift
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
valgrind --tool=callgrind --dump-instr=yes --callgrind-out-file="$WORK/cg" "$@" >/dev/null 2>&1
python3 - "$WORK/cg" "$1" "$N" <<'PY'
import collections, re, subprocess, sys
path, binary, n = sys.argv[1], sys.argv[2], float(sys.argv[3])
cost, by_fn, names, fn, addr, skip = collections.Counter(), collections.Counter(), {}, "", 0, False
for line in open(path):
    line = line.rstrip("\n")
    if not line:
        continue
    m = re.match(r"(c?fn)=\((\d+)\)(?: (.*))?", line)
    if m:
        if m.group(3):
            names[m.group(2)] = m.group(3)
        if m.group(1) == "fn":
            fn = names.get(m.group(2), "")
        continue
    if line.startswith("calls="):
        skip = True  # the next cost line is a call's inclusive cost
        continue
    if line[0] in "0123456789+-*":
        tok = line.split()
        a = tok[0]
        addr = addr if a == "*" else addr + int(a[1:], 0) if a[0] == "+" else \
            addr - int(a[1:], 0) if a[0] == "-" else int(a, 0)
        if skip:
            skip = False
        elif len(tok) >= 3:
            cost[(fn, addr)] += int(tok[2])
            by_fn[fn] += int(tok[2])
print(f"total {sum(by_fn.values()) / n:.0f} instructions per sample")
for f, c in by_fn.most_common(12):
    print(f"  {c / n:7.1f}  {f[:100]}")
own = {a: c for (f, a), c in cost.items()}
dis = subprocess.run(["objdump", "-d", "--no-show-raw-insn", binary], capture_output=True,
                     text=True).stdout
kinds = collections.Counter()
for l in dis.splitlines():
    parts = l.strip().split("\t")
    if len(parts) < 2 or not parts[0].endswith(":"):
        continue
    try:
        a = int(parts[0][:-1], 16)
    except ValueError:
        continue
    if a in own:
        op = parts[1].split()[0]
        kind = ("move" if op.startswith("mov") or op in ("push", "pop", "lea") else
                "compare/test" if op.startswith(("cmp", "ucomi", "comi", "test")) else
                "division" if op.startswith("div") else
                "fp add/sub/mul" if re.match(r"(add|sub|mul)(sd|pd)$", op) else
                "call/ret/jmp" if op in ("call", "ret", "jmp") else
                "conditional jump" if op.startswith("j") else "other")
        kinds[kind] += own[a]
print(f"the binary's own code by kind, {sum(kinds.values()) / n:.0f} per sample:")
for k, c in kinds.most_common():
    print(f"  {c / n:7.1f}  {k}")
PY
