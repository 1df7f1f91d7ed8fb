"""Hex Sheets and Interface Chords against `hexmatch info` and `hexmatch match`.

Meshes: the plate example; and the paper's Figure 9 (a 6 x 6 x 1 grid whose quad path crosses
itself) inflated into one sheet that self-intersects (Figure 9c) or self-touches (9d).
"""
import json
import os

import common
from common import check, hexmatch, info, as_vtu, reader, fetch, cell_array, field_string
from vtkmodules.vtkCommonDataModel import vtkUnstructuredGrid, VTK_HEXAHEDRON
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter

ns = common.load_plugin()
HexSheets, InterfaceChords = ns["HexSheets"], ns["InterfaceChords"]


def grid(n, path):
    """An n x n x 1 grid of unit hexes, node (i, j, k) = i + (n+1) (j + (n+1) k), and, in
    PATH.quads, the vertical quads along the paper's Figure 9 path (0,2) (4,2) (4,4) (2,4) (2,0),
    which crosses itself at (2,2): one 4NMEset."""
    pts = vtkPoints()
    pts.SetDataTypeToDouble()
    for k in range(2):
        for j in range(n + 1):
            for i in range(n + 1):
                pts.InsertNextPoint(i, j, k)
    g = vtkUnstructuredGrid()
    g.SetPoints(pts)
    v = lambda i, j, k: i + (n + 1) * (j + (n + 1) * k)
    for j in range(n):
        for i in range(n):
            g.InsertNextCell(VTK_HEXAHEDRON, 8, [
                v(i, j, 0), v(i + 1, j, 0), v(i + 1, j + 1, 0), v(i, j + 1, 0),
                v(i, j, 1), v(i + 1, j, 1), v(i + 1, j + 1, 1), v(i, j + 1, 1)])
    w = vtkXMLUnstructuredGridWriter()
    w.SetFileName(path)
    w.SetInputData(g)
    w.Write()
    corners = [(0, 2), (4, 2), (4, 4), (2, 4), (2, 0)]
    quads = []
    for (x0, y0), (x1, y1) in zip(corners, corners[1:]):
        steps = max(abs(x1 - x0), abs(y1 - y0))
        dx, dy = (x1 - x0) // steps, (y1 - y0) // steps
        for s in range(steps):
            x, y = x0 + s * dx, y0 + s * dy
            quads.append((v(x, y, 0), v(x + dx, y + dy, 0), v(x + dx, y + dy, 1), v(x, y, 1)))
    with open(path + ".quads", "w") as f:
        for q in quads:
            f.write("%d %d %d %d\n" % q)
    return path


base = grid(6, os.path.join(common.WORK, "figure9.vtu"))
meshes = [as_vtu("plate-21x24.msh")]
for nme in ("self-intersect", "self-touch"):
    out = os.path.join(common.WORK, "figure9-%s.vtu" % nme)
    hexmatch("inflate", base, "-o", out, "--quads", base + ".quads", "--nme", nme)
    meshes.append(out)
    want = info(out)
    check(want[nme.replace("-", "_") + "ing_sheets"] == 1,
          "Figure 9 inflated (%s) has one such sheet" % nme)

# ---- Hex Sheets ------------------------------------------------------------------------------
for path in meshes:
    name = os.path.basename(path)
    want = info(path)
    f = HexSheets(Input=reader(path))
    out = fetch(f)
    fd = out.GetFieldData()
    count = fd.GetArray("sheets").GetValue(0)
    check(count == want["sheets"], "%s: %d sheets, hexmatch info's %d" % (name, count,
                                                                          want["sheets"]))
    sheet = cell_array(out, "sheet")
    ids = sorted({s for t in sheet for s in t})
    check(ids == list(range(want["sheets"])), "%s: every sheet id 0..%d is on some hex"
          % (name, want["sheets"] - 1))
    for array, key in (("sheet_self_intersecting", "self_intersecting_sheets"),
                       ("sheet_self_touching", "self_touching_sheets"),
                       ("sheet_closed", "closed_sheets")):
        a = fd.GetArray(array)
        n = sum(a.GetValue(i) for i in range(a.GetNumberOfTuples()))
        check(n == want[key], "%s: %d %s, hexmatch info's %d" % (name, n, key, want[key]))
    crossing = cell_array(out, "self_intersecting")
    expect_crossing = sum(1 for t in sheet if len(set(t)) < 3)
    check(sum(crossing) == expect_crossing and (sum(crossing) > 0) ==
          (want["self_intersecting_sheets"] > 0),
          "%s: self_intersecting on the %d hexes where a sheet crosses itself"
          % (name, expect_crossing))
    touching = cell_array(out, "self_touching")
    check((sum(touching) > 0) == (want["self_touching_sheets"] > 0),
          "%s: self_touching hexes exactly when a sheet self-touches" % name)
    # One sheet alone: its hexes only.
    f.SheetId = sheet[0][0]
    one = fetch(f)
    n_in = sum(1 for t in sheet if sheet[0][0] in t)
    check(one.GetNumberOfCells() == n_in, "%s: SheetId %d keeps its %d hexes"
          % (name, sheet[0][0], n_in))

# ---- Interface Chords, one mesh: the chords of each surface ---------------------------------
plate = as_vtu("plate-21x24.msh")
want = info(plate)
out = fetch(InterfaceChords(InputA=reader(plate)))
surface = cell_array(out, "surface")
for s in want["surfaces"]:
    n = surface.count(s["id"])
    check(n == s["chords"], "plate surface %d: %d chords, hexmatch info's %d"
          % (s["id"], n, s["chords"]))
check(out.GetNumberOfLines() == sum(s["chords"] for s in want["surfaces"]),
      "plate: one polyline per chord")
one = fetch(InterfaceChords(InputA=reader(plate), SurfaceA=1))
check(set(cell_array(one, "surface")) == {1}, "SurfaceA = 1 keeps surface 1's chords only")

# ---- Quadratic hexes (20 nodes, as ParaView reads a second-order model): on their corners ---
quad = common.quadratic_vtu(plate)
sheets = fetch(HexSheets(Input=reader(quad)))
check(sheets.GetFieldData().GetArray("sheets").GetValue(0) == want["sheets"] and
      sheets.GetNumberOfCells() == want["hexes"] and sheets.GetNumberOfPoints() == want["nodes"],
      "quadratic plate: Hex Sheets shows the linear plate's %d sheets on its %d hexes and %d "
      "nodes (got %d sheets, %d cells, %d points)"
      % (want["sheets"], want["hexes"], want["nodes"],
         sheets.GetFieldData().GetArray("sheets").GetValue(0), sheets.GetNumberOfCells(),
         sheets.GetNumberOfPoints()))
chords = fetch(InterfaceChords(InputA=reader(quad)))
check(cell_array(chords, "surface") == surface,
      "quadratic plate: Interface Chords gives the linear plate's %d chords, surface by surface"
      % len(surface))

# ---- Interface Chords, two meshes: paired and unpaired as matching pairs them ---------------
stiff = as_vtu("stiffener-29x30.msh")
report = os.path.join(common.WORK, "chords-report.json")
hexmatch("match", plate, stiff, "-o", os.path.join(common.WORK, "chords-cli.vtu"),
         "--modify", "a", "--report", report, "-q")
want = json.load(open(report))["interface"]
out = fetch(InterfaceChords(InputA=reader(plate), InputB=reader(stiff)))
side, paired = cell_array(out, "side"), cell_array(out, "paired")
check(side.count(1) == want["chords_a"] and side.count(2) == want["chords_b"],
      "pair: %d chords of A and %d of B, the CLI's %d and %d"
      % (side.count(1), side.count(2), want["chords_a"], want["chords_b"]))
pairs = sum(1 for s, p in zip(side, paired) if s == 1 and p)
check(pairs == want["pairs_relaxed"], "pair: %d paired chords of A, the CLI's %d pairs"
      % (pairs, want["pairs_relaxed"]))
strict = sum(1 for s, p in zip(side, cell_array(out, "strict")) if s == 1 and p)
check(strict == want["pairs_initial"], "pair: %d strict pairs (Definition 1), the CLI's %d"
      % (strict, want["pairs_initial"]))
quad_pair = fetch(InterfaceChords(InputA=reader(quad), InputB=reader(stiff)))
check(cell_array(quad_pair, "side") == side and cell_array(quad_pair, "paired") == paired,
      "pair, the plate quadratic: the same chords, paired alike")
partner = cell_array(out, "partner")
chord = cell_array(out, "chord")
b_of = {chord[i]: partner[i] for i in range(len(side)) if side[i] == 2}
check(all(b_of.get(partner[i]) == chord[i] for i in range(len(side))
          if side[i] == 1 and partner[i] >= 0), "pair: partners are mutual")

common.finish()
