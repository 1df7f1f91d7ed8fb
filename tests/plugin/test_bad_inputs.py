"""Bad inputs give an error in ParaView's Output Messages, an empty output, and no crash.

- a tetrahedral mesh as InputA;
- two meshes that do not touch (the stiffener moved away from the plate): the same words as
  `hexmatch match` prints for the same two files;
- the hostile inputs of issue #6, each also given to the CLI (which must exit 2 or 3, write
  nothing and leave its input as it was): a wedge mixed in, a partly inverted hex, a NaN
  coordinate, an empty mesh, footprints that differ;
- quadratic hexes: the message names the ways out (Linear, `hexmatch convert --linear`), and
  both work.
"""
import os
import re

import common
from common import check, hexmatch, as_vtu, reader, fetch, Errors
from paraview import simple

ns = common.load_plugin()
MatchInterface = ns["MatchInterface"]
plate, stiff = as_vtu("plate-21x24.msh"), as_vtu("stiffener-29x30.msh")


def message(errors, prefix):
    """The text after `prefix` in the first error naming it."""
    for m in errors.messages:
        if prefix in m:
            return m[m.index(prefix) + len(prefix):].strip()
    return None


# A tetrahedral mesh.
tets = simple.Tetrahedralize(Input=simple.Wavelet())
f = MatchInterface(InputA=tets, InputB=reader(plate))
errors = Errors(f)
out = fetch(f)
text = message(errors, "Match Interface: error: ") or ""
check("InputA is not an all-hex mesh" in text and "Tetra" in text,
      "tetrahedra: the error names InputA and its tetrahedra (%r)" % text[:160])
check(out is None or out.GetNumberOfCells() == 0, "tetrahedra: the output is empty")

# Two meshes that do not touch.
far = simple.Transform(Input=reader(stiff))
far.Transform.Translate = [0, 0, 50]
far_file = common.save(far, os.path.join(common.WORK, "stiffener-far.vtu"))
_, cli_err = hexmatch("match", plate, far_file, "-o", os.path.join(common.WORK, "never.vtu"),
                      expect=3)
check(not os.path.exists(os.path.join(common.WORK, "never.vtu")), "the CLI wrote nothing")
f = MatchInterface(InputA=reader(plate), InputB=reader(far_file))
errors = Errors(f)
out = fetch(f)
text = message(errors, "Match Interface: ") or ""
check(out is None or out.GetNumberOfCells() == 0, "no touch: the output is empty")
# The CLI says which files A and B are; the plugin says which inputs.
cli = cli_err[cli_err.index("hexmatch match: ") + len("hexmatch match: "):]
cli = cli.replace(" (A is %s, B %s)" % (plate, far_file), "").strip()
mine = text.replace(" (A is InputA, B InputB)", "").strip()
check(bool(mine) and mine == cli, "no touch: the plugin's message is the CLI's:\n  plugin: %r\n"
      "  CLI:    %r" % (mine, cli))
check(re.search(r"do not touch|apart|gap", mine) is not None,
      "no touch: the message says the meshes do not touch")

# ---- Hostile inputs (issue #6): what the plugin says, against what the CLI says -----------
from vtkmodules.vtkCommonDataModel import VTK_WEDGE


def variant(name, change):
    """The plate, changed by `change(grid)`, written as WORK/name.vtu."""
    return common.changed_vtu(plate, name, change)


def first_hex(g):
    for c in range(g.GetNumberOfCells()):
        if g.GetCellType(c) == 12:  # VTK_HEXAHEDRON
            return c
    raise AssertionError("no hex")


def add_wedge(g):
    h = g.GetCell(first_hex(g)).GetPointIds()
    g.InsertNextCell(VTK_WEDGE, 6, [h.GetId(k) for k in (0, 1, 3, 4, 5, 7)])
    cd = g.GetCellData()
    for i in range(cd.GetNumberOfArrays()):
        a = cd.GetArray(i)
        a.InsertNextTuple(a.GetTuple(0))


def invert(g):
    c = first_hex(g) + 7
    ids = g.GetCell(c).GetPointIds()
    nodes = [ids.GetId(k) for k in range(8)]
    nodes[0], nodes[1] = nodes[1], nodes[0]  # a bow tie: partly inverted, not mirrored
    g.ReplaceCell(c, 8, nodes)


def nan_point(g):
    g.GetPoints().SetPoint(5, float("nan"), 0, 0)


def empty(g):
    g.Initialize()


def plugin_error(a_file, b_file):
    f = MatchInterface(InputA=reader(a_file), InputB=reader(b_file), Modify="A")
    errors = Errors(f)
    out = fetch(f)
    check(out is None or out.GetNumberOfCells() == 0, "%s: the output is empty"
          % os.path.basename(a_file))
    simple.Delete(f)
    # The filter's own message (ParaView's executive adds one of its own after it).
    return next((m for m in errors.messages if "vtkExecutive" not in m), "")


def cli_error(a_file, b_file, code):
    target = os.path.join(common.WORK, "never.vtu")
    before = open(a_file, "rb").read()
    _, err = hexmatch("match", a_file, b_file, "-o", target, "--modify", "a", expect=code)
    check(not os.path.exists(target), "%s: the CLI wrote nothing" % os.path.basename(a_file))
    check(open(a_file, "rb").read() == before, "%s: the input is unchanged"
          % os.path.basename(a_file))
    return err


def body(text, prefix, sides):
    """The words after `prefix`, without the part that says which inputs A and B are."""
    if prefix not in text:
        return None
    return text[text.index(prefix) + len(prefix):].replace(sides, "").strip()


# Wedges mixed in: both name the cell type and count.
wedge = variant("plate-with-wedge", add_wedge)
mine, cli = plugin_error(wedge, stiff), cli_error(wedge, stiff, 2)
check("1 vtkWedge" in mine and "InputA" in mine, "wedge: the plugin names 1 wedge in InputA (%r)"
      % mine[-200:])
check(re.search(r"\b1\b.*wedge", cli, re.I) is not None, "wedge: the CLI names 1 wedge (%r)"
      % cli[-200:])

# A partly inverted hex: the library refuses it by id, in the same words from both.
bad = variant("plate-inverted", invert)
mine = body(plugin_error(bad, stiff), "Match Interface: error: ", " (A is InputA, B InputB)")
cli = body(cli_error(bad, stiff, 2), "hexmatch: error: ", " (A is %s, B %s)" % (bad, stiff))
check(mine is not None and mine == cli and "7" in mine,
      "inverted hex: the plugin's message is the CLI's and names hex 7:\n  plugin: %r\n"
      "  CLI:    %r" % (mine, cli))

# A mirrored hex (corners in reversed order): refused, unless FixOrientation (--fix-orientation).
def mirror(g):
    c = first_hex(g) + 3
    ids = g.GetCell(c).GetPointIds()
    g.ReplaceCell(c, 8, [ids.GetId(k) for k in (0, 3, 2, 1, 4, 7, 6, 5)])


mirrored = variant("plate-mirrored", mirror)
mine = plugin_error(mirrored, stiff)
check("hex 3" in mine and "fix-orientation" in mine,
      "mirrored hex: refused, naming hex 3 and the way out (%r)" % mine[-240:])
fixed = MatchInterface(InputA=reader(mirrored), InputB=reader(stiff), Modify="A",
                       FixOrientation=1)
check(fetch(fixed).GetNumberOfCells() > 0, "mirrored hex: matched with FixOrientation")

# A NaN coordinate: named by its node.
nan = variant("plate-nan", nan_point)
mine, cli = plugin_error(nan, stiff), cli_error(nan, stiff, 2)
check("InputA: node 5" in mine, "NaN: the plugin names InputA's node 5 (%r)" % mine[-200:])
check("point 5" in cli or "node 5" in cli, "NaN: the CLI names node 5 (%r)" % cli[-200:])

# An empty mesh.
nothing = variant("plate-empty", empty)
mine = plugin_error(nothing, stiff)
check("InputA has no hexahedra" in mine, "empty: the plugin says InputA has no hexahedra (%r)"
      % mine[-200:])
cli_error(nothing, stiff, 2)

# Footprints that differ (4.1): the stiffener half off the plate, in the same words from both.
half = simple.Transform(Input=reader(stiff))
half.Transform.Translate = [10.5, 0, 0]
half_file = common.save(half, os.path.join(common.WORK, "stiffener-half-off.vtu"))
mine = body(plugin_error(plate, half_file), "Match Interface: ", " (A is InputA, B InputB)")
cli = body(cli_error(plate, half_file, 3), "hexmatch match: ",
           " (A is %s, B %s)" % (plate, half_file))
check(mine is not None and mine == cli and "corner" in mine,
      "footprints differ: the plugin's message is the CLI's and names a corner:\n"
      "  plugin: %r\n  CLI:    %r" % (mine, cli))

# Quadratic hexes (20 nodes): refused, naming them and the way out, which then works.
quad20 = common.quadratic_vtu(plate)
mine = plugin_error(quad20, stiff)
check("QuadraticHexahedron" in mine and "turn Linear on" in mine and
      "hexmatch convert --linear" in mine,
      "quadratic hexes: the plugin names them, Linear and `hexmatch convert --linear` (%r)"
      % mine[-300:])
linear = os.path.join(common.WORK, "plate-linear.vtu")
hexmatch("convert", "--linear", quad20, linear)
check(common.info(linear)["hexes"] == common.info(plate)["hexes"] and
      common.info(linear)["nodes"] == common.info(plate)["nodes"],
      "quadratic hexes: `hexmatch convert --linear` gives the plate's nodes and hexes")
plain = fetch(MatchInterface(InputA=reader(linear), InputB=reader(stiff), Modify="A"))
check(plain.GetNumberOfCells() > 0, "quadratic hexes: the linear mesh matches")
# Or in ParaView: Linear takes them on their corners, and the match is the linear plate's.
on_corners = fetch(MatchInterface(InputA=reader(quad20), InputB=reader(stiff), Modify="A",
                                  Linear=1))
check(on_corners.GetNumberOfCells() == plain.GetNumberOfCells() and
      on_corners.GetNumberOfPoints() == plain.GetNumberOfPoints(),
      "quadratic hexes: with Linear, the match of the linear plate (%d cells, %d points; "
      "the linear plate's: %d, %d)" % (on_corners.GetNumberOfCells(),
                                       on_corners.GetNumberOfPoints(),
                                       plain.GetNumberOfCells(), plain.GetNumberOfPoints()))

# The filter still works afterwards on good inputs: nothing was left broken.
good = fetch(MatchInterface(InputA=reader(plate), InputB=reader(stiff), Modify="A"))
check(good.GetNumberOfCells() > 0, "after the errors, a good pair still matches")

common.finish()
