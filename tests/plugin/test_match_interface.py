"""Match Interface inside ParaView gives what `hexmatch match` gives on the same files.

For each example pair: load the plugin, run MatchInterface on the two .vtu files, fetch the
output, and compare it with the CLI's output and report: the same hex counts (in all, from A,
from B), the same minimum scaled Jacobian, a conforming mesh (`hexmatch info` finds no problem
and the same boundary as in the CLI's output), Modified on exactly the hexes matching changed.
"""
import json
import os

import common
from common import check, hexmatch, info, as_vtu, reader, fetch, cell_array, field_string

ns = common.load_plugin()
MatchInterface = ns["MatchInterface"]

PAIRS = [
    # (A, B, Modify): the paper's Section 5.2, the plate changing; then both sides free.
    ("plate-21x24.msh", "stiffener-29x30.msh", "A"),
    ("plate-21x24.msh", "stiffener-29x30.msh", "Both"),
]

for a_name, b_name, modify in PAIRS:
    label = "%s + %s (Modify %s)" % (a_name, b_name, modify)
    a, b = as_vtu(a_name), as_vtu(b_name)
    tag = "%s-%s-%s" % (a_name[:5], b_name[:5], modify)
    cli_out = os.path.join(common.WORK, tag + "-cli.vtu")
    cli_report = os.path.join(common.WORK, tag + "-cli.json")
    hexmatch("match", a, b, "-o", cli_out, "--modify", modify.lower(), "--report", cli_report,
             "-q")
    want = json.load(open(cli_report))

    f = MatchInterface(InputA=reader(a), InputB=reader(b))
    f.Modify = modify
    out = fetch(f)
    check(out.GetNumberOfCells() == want["after"]["elements"],
          "%s: %d hexes, the CLI's %d" % (label, out.GetNumberOfCells(),
                                          want["after"]["elements"]))
    block = cell_array(out, "block")
    check(block is not None and block.count(1) == want["after"]["elements_a"]
          and block.count(2) == want["after"]["elements_b"],
          "%s: block 1 on A's %d hexes, 2 on B's %d" % (label, want["after"]["elements_a"],
                                                      want["after"]["elements_b"]))
    sj = cell_array(out, "ScaledJacobian")
    check(sj is not None and abs(min(sj) - want["after"]["min_scaled_jacobian"]) < 1e-9,
          "%s: minimum scaled Jacobian %.6f, the CLI's %.6f"
          % (label, min(sj) if sj else float("nan"), want["after"]["min_scaled_jacobian"]))
    report = json.loads(field_string(out, "MatchReport") or "{}")
    check(report.get("conforming") is True, "%s: the report says conforming" % label)
    check(report.get("interface", {}) == want["interface"],
          "%s: the same interface, chords and operations as the CLI's report" % label)
    check("after matching" in (field_string(out, "MatchReportText") or ""),
          "%s: the report's text is in the field data" % label)

    # Conforming: the saved output is a valid mesh whose boundary is the CLI output's boundary
    # (the interface quads are gone from both: no face of three hexes, none left unjoined).
    mine = common.save(f, os.path.join(common.WORK, tag + "-plugin.vtu"))
    got, ref = info(mine), info(cli_out)
    check(got["problems"] == [], "%s: hexmatch info finds no problem in the output (%s)"
          % (label, got["problems"][:3]))
    for key in ("hexes", "nodes", "quads", "boundary_quads", "sheets", "min_scaled_jacobian"):
        check(got[key] == ref[key], "%s: %s %s, the CLI output's %s" % (label, key, got[key],
                                                                        ref[key]))

    modified = cell_array(out, "Modified")
    changed = sum(1 for m in modified if m)
    created = want["after"]["elements"] - want["before"]["elements"]
    check(changed >= max(created, 1), "%s: %d hexes Modified, at least the %d created"
          % (label, changed, created))
    if modify == "A":
        check(all(m == 0 for m, s in zip(modified, block) if s == 2),
              "%s: no hex of B is Modified (B may not change)" % label)
    check(changed < len(modified), "%s: hexes away from the interface are not Modified" % label)

# Progress: ParaView's progress bar follows the library's steps, from 0 to 1.
a, b = as_vtu("plate-21x24.msh"), as_vtu("stiffener-29x30.msh")
f = MatchInterface(InputA=reader(a), InputB=reader(b), Modify="A")
seen = []
alg = f.GetClientSideObject()
alg.AddObserver("ProgressEvent",
                lambda o, e: seen.append((o.GetProgress(), o.GetProgressText() or "")))
fetch(f)
steps = [t for _, t in seen]
check(len(seen) >= 4 and seen[-1][0] == 1.0, "progress: %d reports, ending at 1 (%s)"
      % (len(seen), seen[-1] if seen else None))
check(all(x <= y for (x, _), (y, _) in zip(seen, seen[1:])), "progress never goes back")
check("matching chords" in steps and "merging" in steps,
      "progress names the library's steps (%s)" % sorted(set(steps)))

# The paper's Section 5.1 pair with one attempt only (Retry off, the CLI's --no-retry), which
# cannot match it: the plugin refuses it with the CLI's words, and no output passes for a result.
a, b = as_vtu("paved-a.msh"), as_vtu("mapped-b.msh")
_, cli_err = hexmatch("match", a, b, "-o", os.path.join(common.WORK, "never.vtu"), "--no-retry",
                      expect=3)
f = MatchInterface(InputA=reader(a), InputB=reader(b))
f.Retry = 0
errors = common.Errors(f)
out = fetch(f)
check(out is None or out.GetNumberOfCells() == 0, "5.1 paved, one attempt: the output is empty")
mine = next((m for m in errors.messages if "Match Interface: " in m), "")
mine = mine[mine.find("Match Interface: ") + len("Match Interface: "):].replace(
    " (A is InputA, B InputB)", "").strip()
cli = cli_err[cli_err.index("hexmatch match: ") + len("hexmatch match: "):].replace(
    " (A is %s, B %s)" % (a, b), "").strip()
check(bool(mine) and mine == cli, "5.1 paved, one attempt: the plugin's refusal is the CLI's, "
      "chord by chord (%d lines)" % len(cli.splitlines()))

# With the defaults both retry until the pair matches (only A changing, through its 8 layers),
# and agree on every attempt and on the result.
cli_out = os.path.join(common.WORK, "paved-defaults-cli.vtu")
cli_report = os.path.join(common.WORK, "paved-defaults-cli.json")
hexmatch("match", a, b, "-o", cli_out, "--report", cli_report, "-q")
want = json.load(open(cli_report))
f = MatchInterface(InputA=reader(a), InputB=reader(b))
out = fetch(f)
report = json.loads(field_string(out, "MatchReport") or "{}") if out else {}
strip = lambda tries: [{k: v for k, v in t.items() if k != "seconds"} for t in tries]
check(report.get("conforming") is True and len(want["attempts"]) > 1
      and strip(report.get("attempts", [])) == strip(want["attempts"]),
      "5.1 paved, the defaults: matched after the CLI's attempts (%s)"
      % [(t["modify"], t["depth"], t["matched"]) for t in report.get("attempts", [])])
check(out is not None and out.GetNumberOfCells() == want["after"]["elements"],
      "5.1 paved, the defaults: the CLI's %d hexes" % want["after"]["elements"])

# AcceptableQuality is the CLI's --acceptable-quality: at 0, the finer paved face against the
# 10 x 10 mapped one, the changes kept within 4 layers (MaxDepth, --max-depth), ends at the first
# attempt that matches (depth 4, a hex near 0.03), as the CLI does with --acceptable-quality 0.
a, b = as_vtu("paved-fine-a.msh"), as_vtu("mapped-10-b.msh")
cli_report = os.path.join(common.WORK, "paved-fine-q0-cli.json")
hexmatch("match", a, b, "-o", os.path.join(common.WORK, "paved-fine-q0-cli.vtu"),
         "--acceptable-quality", "0", "--max-depth", "4", "--report", cli_report, "-q")
want = json.load(open(cli_report))
f = MatchInterface(InputA=reader(a), InputB=reader(b))
f.AcceptableQuality = 0
f.MaxDepth = 4
out = fetch(f)
report = json.loads(field_string(out, "MatchReport") or "{}") if out else {}
check(report.get("conforming") is True and report.get("depth") == want["depth"] == 4
      and abs(report["after"]["min_scaled_jacobian"] - want["after"]["min_scaled_jacobian"]) < 1e-9
      and want["after"]["min_scaled_jacobian"] < 0.3,
      "AcceptableQuality 0: the CLI's first good-or-not match (depth %s, min %s)"
      % (report.get("depth"), report.get("after", {}).get("min_scaled_jacobian")))

common.finish()
