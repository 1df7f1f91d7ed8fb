"""Shared helpers of the plugin tests (run with pvpython --force-offscreen-rendering).

Every test script takes: PLUGIN (HexMatch.so) HEXMATCH (the CLI) RESOURCES (folder) WORK (a
scratch folder of its own). The CLI is the reference: what the plugin computes inside ParaView
must be what `hexmatch` computes on the same files.
"""
import json
import os
import subprocess
import sys

from paraview import simple
from paraview import servermanager
from vtkmodules.util.misc import calldata_type
from vtkmodules.util.vtkConstants import VTK_STRING

PLUGIN, HEXMATCH, RESOURCES, WORK = sys.argv[1:5]
os.makedirs(WORK, exist_ok=True)
failures = []


def check(condition, what):
    """Records a failed expectation (the script goes on, and exits 1 at the end)."""
    print(("ok    " if condition else "FAIL  ") + what, flush=True)
    if not condition:
        failures.append(what)


def finish():
    if failures:
        print("%d expectation(s) failed:" % len(failures))
        for f in failures:
            print("  " + f)
        sys.exit(1)
    print("all expectations met")


def load_plugin():
    simple.LoadPlugin(PLUGIN, remote=False, ns=globals())
    for name in ("MatchInterface", "HexSheets", "InterfaceChords"):
        check(hasattr(simple, name) or name in globals(), "the plugin provides " + name)
    return globals()


def hexmatch(*args, expect=0):
    """Runs the CLI; returns (stdout, stderr)."""
    p = subprocess.run([HEXMATCH, *args], capture_output=True, text=True)
    if p.returncode != expect:
        raise RuntimeError("hexmatch %s exited %d (expected %d):\n%s%s"
                           % (" ".join(args), p.returncode, expect, p.stdout, p.stderr))
    return p.stdout, p.stderr


def as_vtu(name):
    """A resource mesh converted to .vtu (ParaView's own reader reads it)."""
    out = os.path.join(WORK, os.path.splitext(name)[0] + ".vtu")
    if not os.path.exists(out):
        hexmatch("convert", os.path.join(RESOURCES, name), out)
    return out


def info(path):
    return json.loads(hexmatch("info", "--json", path)[0])


def reader(path):
    return simple.XMLUnstructuredGridReader(FileName=[path])


def fetch(proxy):
    proxy.UpdatePipeline()
    return servermanager.Fetch(proxy)


def cell_array(data, name):
    a = data.GetCellData().GetArray(name)
    if a is None:
        return None
    n = a.GetNumberOfComponents()
    if n == 1:
        return [a.GetValue(i) for i in range(a.GetNumberOfTuples())]
    as_type = float if a.GetDataType() in (10, 11) else int  # VTK_FLOAT, VTK_DOUBLE
    return [tuple(as_type(a.GetComponent(i, c)) for c in range(n))
            for i in range(a.GetNumberOfTuples())]


def field_string(data, name):
    a = data.GetFieldData().GetAbstractArray(name)
    return a.GetValue(0) if a is not None and a.GetNumberOfValues() > 0 else None


def save(proxy, path):
    simple.SaveData(path, proxy=proxy)
    return path


def make_quadratic(g):
    """Turns the hexes of the vtkUnstructuredGrid g into 20-node quadratic hexes, a mid-edge
    node at the middle of each edge (one per hex and edge: nodes no two hexes share, as a
    reader need not merge them); other cells, cell data and field data are kept."""
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkUnstructuredGrid
    edges = [(0, 1), (1, 2), (2, 3), (3, 0), (4, 5), (5, 6), (6, 7), (7, 4),
             (0, 4), (1, 5), (2, 6), (3, 7)]  # VTK's order of a quadratic hex's mid-edge nodes
    q = vtkUnstructuredGrid()
    pts = vtkPoints()
    pts.DeepCopy(g.GetPoints())
    q.SetPoints(pts)
    q.Allocate(g.GetNumberOfCells())
    for c in range(g.GetNumberOfCells()):
        ids = g.GetCell(c).GetPointIds()
        nodes = [ids.GetId(k) for k in range(ids.GetNumberOfIds())]
        if g.GetCellType(c) != 12:
            q.InsertNextCell(g.GetCellType(c), len(nodes), nodes)
            continue
        for a, b in edges:
            pa, pb = g.GetPoint(nodes[a]), g.GetPoint(nodes[b])
            nodes.append(pts.InsertNextPoint([(x + y) / 2 for x, y in zip(pa, pb)]))
        q.InsertNextCell(25, 20, nodes)  # VTK_QUADRATIC_HEXAHEDRON
    q.GetCellData().ShallowCopy(g.GetCellData())
    q.GetFieldData().ShallowCopy(g.GetFieldData())
    g.DeepCopy(q)


def changed_vtu(path, name, change):
    """The .vtu at path, changed by `change(grid)` (a vtkUnstructuredGrid), as WORK/name.vtu."""
    from vtkmodules.vtkCommonDataModel import vtkUnstructuredGrid
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader, vtkXMLUnstructuredGridWriter
    r = vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    g = vtkUnstructuredGrid()
    g.DeepCopy(r.GetOutput())
    change(g)
    out = os.path.join(WORK, name + ".vtu")
    w = vtkXMLUnstructuredGridWriter()
    w.SetFileName(out)
    w.SetInputData(g)
    w.Write()
    return out


def quadratic_vtu(path):
    """The .vtu at path with its hexes made quadratic (make_quadratic), as WORK/NAME-quadratic.vtu."""
    return changed_vtu(path, os.path.splitext(os.path.basename(path))[0] + "-quadratic",
                       make_quadratic)


class Errors:
    """Collects the error messages a filter reports (what ParaView shows in Output Messages)."""

    def __init__(self, proxy):
        self.messages = []
        obj = proxy.GetClientSideObject()

        @calldata_type(VTK_STRING)
        def on_error(_obj, _event, message):
            self.messages.append(message)

        obj.AddObserver("ErrorEvent", on_error)
        obj.GetExecutive().AddObserver("ErrorEvent", on_error)
        self._keep = on_error

    def text(self):
        return "\n".join(self.messages)
