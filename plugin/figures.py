"""Renders the README's pictures with the plugin (pvbatch --force-offscreen-rendering).

Usage: pvbatch --force-offscreen-rendering plugin/figures.py PLUGIN HEXMATCH RESOURCES OUT

For each example pair, into OUT (resources/figures/):
  <pair>-before.png   the chords of both interface surfaces before matching, seen from above:
                      A's on the left, B's on the right, paired in grey, unpaired in red
                      (Interface Chords);
  <pair>-after.png    A's side of the interface after matching, seen from above: its quads are
                      now B's, coloured by Modified (Match Interface);
  <pair>-sheets.png   a section through the merged mesh, coloured by Modified: the sheets
                      matching inserted next to the interface.
A pair that cannot be matched gets only its "before" picture. Section 5.1's paved pair is
matched with Depth 6 and Gamma 1 (hexmatch match --depth 6 --gamma 1).
"""
import os
import re
import subprocess
import sys

from paraview import simple, servermanager

PLUGIN, HEXMATCH, RESOURCES, OUT = sys.argv[1:5]
os.makedirs(OUT, exist_ok=True)
simple.LoadPlugin(PLUGIN, remote=False, ns=globals())
work = os.path.join(OUT, ".work")
os.makedirs(work, exist_ok=True)

# (name, A, B, Match Interface's properties); "plate-21x24.geo:layers=8" is the .geo meshed by
# Gmsh with a parameter.
PAIRS = [
    ("plate-stiffener", "plate-21x24.msh", "stiffener-29x30.msh", {"Modify": "A"}),
    ("deep-plate-stiffener", "plate-21x24.geo:layers=8", "stiffener-29x30.msh", {"Modify": "A"}),
    ("paved-mapped", "paved-a.msh", "mapped-b.msh", {"Modify": "A", "Depth": 6, "Gamma": 1.0}),
]
SIZE = [900, 700]


def vtu(name):
    source = os.path.join(RESOURCES, name)
    if ":" in name:  # a .geo with one DefineNumber parameter changed, meshed here
        geo, setting = name.split(":")
        key, value = setting.split("=")
        stem = os.path.join(work, "%s-%s%s" % (os.path.splitext(geo)[0], key, value))
        text = open(os.path.join(RESOURCES, geo)).read()
        changed = re.sub(r"(\b%s\s*=\s*DefineNumber\[)\s*[-\d.]+" % key, r"\g<1>" + value, text)
        assert changed != text, "%s has no DefineNumber parameter %s" % (geo, key)
        open(stem + ".geo", "w").write(changed)
        source = stem + ".msh"
        subprocess.run(["gmsh", "-3", stem + ".geo", "-format", "msh4", "-o", source],
                       check=True, capture_output=True)
    out = os.path.join(work, os.path.splitext(os.path.basename(source))[0] + ".vtu")
    subprocess.run([HEXMATCH, "convert", source, out], check=True, capture_output=True)
    return simple.XMLUnstructuredGridReader(FileName=[out])


def view_from_above(view, bounds):
    cx, cy = (bounds[0] + bounds[1]) / 2, (bounds[2] + bounds[3]) / 2
    view.CameraPosition = [cx, cy, 100]
    view.CameraFocalPoint = [cx, cy, 0]
    view.CameraViewUp = [0, 1, 0]
    view.CameraParallelProjection = 1
    view.ResetCamera()


def new_view():
    view = simple.CreateView("RenderView")
    view.ViewSize = SIZE
    view.OrientationAxesVisibility = 1
    view.Background = [1, 1, 1]
    try:
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    return view


def save(view, name):
    path = os.path.join(OUT, name)
    simple.SaveScreenshot(path, view, ImageResolution=SIZE)
    print("wrote", path)
    simple.Delete(view)


def show_modified(source):
    """A new view of `source` with its hex edges, coloured by Modified (blue 0, red 1)."""
    view = new_view()
    d = simple.Show(source, view)
    d.SetRepresentationType("Surface With Edges")
    simple.ColorBy(d, ("CELLS", "Modified"))
    lut = simple.GetColorTransferFunction("Modified")
    lut.ApplyPreset("Cool to Warm", True)
    lut.RescaleTransferFunction(0.0, 1.0)
    d.LookupTable = lut
    d.SetScalarBarVisibility(view, False)
    return view


for tag, a_file, b_file, properties in PAIRS:
    a, b = vtu(a_file), vtu(b_file)

    # Before: the chords of both interfaces, paired or not.
    # A's chords on the left, B's moved to the right of them.
    chords = InterfaceChords(InputA=a, InputB=b)  # noqa: F821 (the plugin defines it)
    chords.UpdatePipeline()
    width = chords.GetDataInformation().GetBounds()
    width = width[1] - width[0]
    view = new_view()
    lut = simple.GetColorTransferFunction("paired")
    lut.RGBPoints = [0, 0.85, 0.1, 0.1, 1, 0.45, 0.45, 0.45]
    lut.RescaleTransferFunction(0.0, 1.0)
    for side in (1, 2):
        part = simple.Threshold(Input=chords, Scalars=["CELLS", "side"])
        part.LowerThreshold, part.UpperThreshold = side, side
        if side == 2:
            part = simple.Transform(Input=part)
            part.Transform.Translate = [1.15 * width, 0, 0]
        d = simple.Show(part, view)
        d.LineWidth = 2.5
        simple.ColorBy(d, ("CELLS", "paired"))
        d.LookupTable = lut
        d.SetScalarBarVisibility(view, False)
    view_from_above(view, [0, 2.15 * width, *chords.GetDataInformation().GetBounds()[2:4]])
    simple.Render(view)
    save(view, tag + "-before.png")

    match = MatchInterface(InputA=a, InputB=b)  # noqa: F821
    for key, value in properties.items():
        setattr(match, key, value)
    match.UpdatePipeline()
    if servermanager.Fetch(match).GetNumberOfCells() == 0:
        print(tag + ": not matched; only the 'before' picture")
        continue

    # After: A's side, from above: the interface quads it now shares with B.
    a_side = simple.Threshold(Input=match, Scalars=["CELLS", "block"])
    a_side.LowerThreshold, a_side.UpperThreshold = 1, 1
    view = show_modified(a_side)
    view_from_above(view, a_side.GetDataInformation().GetBounds())
    simple.Render(view)
    save(view, tag + "-after.png")

    # The inserted sheets: a section through the merged mesh (whole hexes, not cut ones).
    bounds = match.GetDataInformation().GetBounds()
    section = simple.Clip(Input=match, ClipType="Plane", Crinkleclip=1)
    section.ClipType.Origin = [(bounds[0] + bounds[1]) / 2, (bounds[2] + bounds[3]) / 2, 0]
    section.ClipType.Normal = [1, 0, 0]
    view = show_modified(section)
    cx, cy = (bounds[0] + bounds[1]) / 2, (bounds[2] + bounds[3]) / 2
    view.CameraPosition = [cx + 45, cy - 40, 25]
    view.CameraFocalPoint = [cx, cy, -1]
    view.CameraViewUp = [0, 0, 1]
    view.ResetCamera()
    simple.Render(view)
    save(view, tag + "-sheets.png")
