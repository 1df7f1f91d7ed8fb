"""The GUI test's screenshot is a real picture of a mesh: 800 x 600, many colours (an empty view
has one or two), and the GUI's output had the CLI's number of hexes.
Usage: pvpython check_screenshot.py PNG WANT_HEXES"""
import sys

from vtkmodules.vtkIOImage import vtkPNGReader

png, want = sys.argv[1], int(sys.argv[2])
r = vtkPNGReader()
r.SetFileName(png)
r.Update()
img = r.GetOutput()
w, h, _ = img.GetDimensions()
assert (w, h) == (800, 600), "the screenshot is %dx%d, not 800x600" % (w, h)
px = img.GetPointData().GetScalars()
colours = {tuple(int(px.GetComponent(i, c)) for c in range(3)) for i in range(0, w * h, 7)}
assert len(colours) > 20, "the screenshot shows %d colours: no mesh in view" % len(colours)
cells = int(open(png + ".cells").read())
assert cells == want, "the GUI's output has %d hexes, the CLI's %d" % (cells, want)
print("gui: screenshot %dx%d with %d colours; %d hexes, as the CLI" % (w, h, len(colours), cells))
