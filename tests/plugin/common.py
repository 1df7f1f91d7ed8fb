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
