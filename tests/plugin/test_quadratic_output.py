"""`hexmatch match --quadratic` and `convert --quadratic` as ParaView (and Gmsh) read them.

The match of the 20-node plate against the stiffener (read with --linear), written with 20-node
hexes in each format: ParaView's own readers (.vtu, legacy .vtk, Exodus II) and Gmsh's (the .msh,
which Gmsh converts to .vtk) must see QuadraticHexahedron cells, as many as the linear match has
hexes, and 8-node quads for the surfaces, each mid-edge node at the middle of the edge that
VTK's own cell (vtkQuadraticHexahedron, vtkQuadraticQuad) puts it on. So the node order each
writer uses is the one its format's readers expect: a wrong order puts a node off its edge.
"""
import os
import shutil
import subprocess

import common
from common import check, hexmatch, info, reader, fetch
from paraview import simple, servermanager
from vtkmodules.vtkCommonDataModel import (vtkQuadraticHexahedron, vtkQuadraticQuad,
                                           VTK_QUADRATIC_HEXAHEDRON, VTK_QUADRATIC_QUAD)


def leaves(data):
    """The unstructured grids of a dataset or of a multiblock one (Exodus)."""
    if not data.IsA("vtkMultiBlockDataSet"):
        return [data]
    out, it = [], data.NewIterator()
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        out.append(it.GetCurrentDataObject())
        it.GoToNextItem()
    return out


def corners_of(cell_class):
    """For each mid-edge node of VTK's cell, the two corners it lies between (from the cell's
    own parametric coordinates)."""
    cell = cell_class()
    pc, n = cell.GetParametricCoords(), cell.GetNumberOfPoints()
    r = [pc[3 * k:3 * k + 3] for k in range(n)]
    corners = 8 if n == 20 else 4
    pairs = {}
    for m in range(corners, n):
        for a in range(corners):
            for b in range(a + 1, corners):
                if all(abs((r[a][i] + r[b][i]) / 2 - r[m][i]) < 1e-12 for i in range(3)):
                    pairs[m] = (a, b)
    assert len(pairs) == n - corners
    return pairs


pairs = {VTK_QUADRATIC_HEXAHEDRON: corners_of(vtkQuadraticHexahedron),
         VTK_QUADRATIC_QUAD: corners_of(vtkQuadraticQuad)}


def tally(data):
    """Cells by type, and the mid-edge nodes that are not at the middle of their edge."""
    counts, off = {}, 0
    for g in leaves(data):
        for c in range(g.GetNumberOfCells()):
            t = g.GetCellType(c)
            counts[t] = counts.get(t, 0) + 1
            if t not in pairs:
                continue
            ids = g.GetCell(c).GetPointIds()
            p = [g.GetPoint(ids.GetId(k)) for k in range(ids.GetNumberOfIds())]
            for m, (a, b) in pairs[t].items():
                # (within a thousandth of the edge: ParaView's Exodus reader reads the
                # coordinates as floats; a node of another edge is an edge length away)
                edge = max(abs(p[a][i] - p[b][i]) for i in range(3))
                if max(abs((p[a][i] + p[b][i]) / 2 - p[m][i]) for i in range(3)) > 1e-3 * edge:
                    off += 1
    return counts, off


def read(path):
    if path.endswith(".exo"):
        r = simple.ExodusIIReader(FileName=[path])
        r.SideSetArrayStatus = r.SideSetArrayStatus.Available
    elif path.endswith(".vtk"):
        r = simple.LegacyVTKReader(FileNames=[path])
    else:
        r = reader(path)
    return fetch(r)


hex20 = os.path.join(common.RESOURCES, "plate-21x24-hex20.msh")
hexmatch("convert", "--linear", "--quadratic", hex20, os.path.join(common.WORK, "hex20.vtu"))
stiff = os.path.join(common.RESOURCES, "stiffener-29x30.msh")
linear = os.path.join(common.WORK, "linear.vtu")
hexmatch("match", hex20, stiff, "--modify", "a", "--linear", "-o", linear, "-q")
want = info(linear)
quads = info(linear)["boundary_quads"]
for ext in ("vtu", "vtk", "exo", "msh"):
    out = os.path.join(common.WORK, "quadratic." + ext)
    hexmatch("match", hex20, stiff, "--modify", "a", "--linear", "--quadratic", "-o", out, "-q")
    seen, how = out, "ParaView"
    if ext == "msh":  # ParaView has no Gmsh reader: Gmsh itself converts its file to .vtk
        gmsh = shutil.which("gmsh")
        check(gmsh is not None, "gmsh is installed (scripts/install-deps.sh)")
        if gmsh is None:
            continue
        seen, how = os.path.join(common.WORK, "quadratic-by-gmsh.vtk"), "Gmsh"
        subprocess.run([gmsh, out, "-save", "-format", "vtk", "-o", seen], check=True,
                       capture_output=True)
    counts, off = tally(read(seen))
    check(counts.get(VTK_QUADRATIC_HEXAHEDRON) == want["hexes"] and
          counts.get(12, 0) == 0,
          "%s as %s reads it: %d quadratic hexes, the linear match's %d (cells by type: %s)"
          % (ext, how, counts.get(VTK_QUADRATIC_HEXAHEDRON, 0), want["hexes"], counts))
    check(counts.get(VTK_QUADRATIC_QUAD, 0) > 0 and counts.get(9, 0) == 0,
          "%s as %s reads it: its surfaces are 8-node quads (%d)"
          % (ext, how, counts.get(VTK_QUADRATIC_QUAD, 0)))
    check(off == 0, "%s as %s reads it: every mid-edge node at the middle of its edge (%d off)"
          % (ext, how, off))

# ---- In ParaView: Match Interface with Linear and Quadratic on --------------------------------
MatchInterface = common.load_plugin()["MatchInterface"]
vtu = os.path.join(common.WORK, "quadratic.vtu")
cli = read(vtu)
out = fetch(MatchInterface(InputA=simple.OpenDataFile(os.path.join(common.WORK, "hex20.vtu")),
                           InputB=reader(common.as_vtu("stiffener-29x30.msh")), Modify="A",
                           Linear=1, Quadratic=1))
counts, off = tally(out)
check(counts == {VTK_QUADRATIC_HEXAHEDRON: want["hexes"]} and off == 0,
      "Match Interface, Quadratic on: %d quadratic hexes, every mid-edge node on its edge (%s, "
      "%d off)" % (want["hexes"], counts, off))
check(out.GetNumberOfPoints() == cli.GetNumberOfPoints(),
      "Match Interface, Quadratic on: the points of `match --quadratic` (%d, the CLI's %d)"
      % (out.GetNumberOfPoints(), cli.GetNumberOfPoints()))

# The curved shell sector with 20-node hexes (its mid-edge nodes on the circles), matched in
# ParaView and by the CLI, both with Quadratic: the same points, coordinate for coordinate, so
# the plugin too puts back the curved nodes of the edges matching leaves in place.
shell20 = os.path.join(common.WORK, "shell-hex20.vtu")
hexmatch("convert", "--linear", "--quadratic",
         os.path.join(common.RESOURCES, "shell-mapped-a-hex20.msh"), shell20)
shell_b = common.as_vtu("shell-b.msh")
cli_out = os.path.join(common.WORK, "shell-cli.vtu")
hexmatch("match", shell20, shell_b, "--modify", "a", "--linear", "--quadratic", "-o", cli_out,
         "-q")
cli = read(cli_out)
mine = fetch(MatchInterface(InputA=reader(shell20), InputB=reader(shell_b), Modify="A",
                            Linear=1, Quadratic=1))
far = max((max(abs(x - y) for x, y in zip(cli.GetPoint(i), mine.GetPoint(i)))
           for i in range(cli.GetNumberOfPoints())), default=None) \
    if cli.GetNumberOfPoints() == mine.GetNumberOfPoints() else None
check(far == 0, "curved shell: Match Interface's points are the CLI's, coordinate for coordinate "
      "(%d and %d points; largest difference %s)"
      % (mine.GetNumberOfPoints(), cli.GetNumberOfPoints(), far))
counts, off = tally(mine)
check(counts.get(VTK_QUADRATIC_HEXAHEDRON) == info(cli_out)["hexes"] and off > 0,
      "curved shell: quadratic hexes, and some mid-edge nodes off the middle of their edge, on "
      "the circles (%d)" % off)

common.finish()
