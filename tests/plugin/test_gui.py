"""Run inside the ParaView GUI: paraview --script=test_gui.py --exit (under Xvfb).

Loads the plugin, applies Match Interface to the example pair from this startup script, shows
the result coloured by Modified and saves a screenshot. The arguments come through the
environment (the GUI takes no script arguments): HEXMATCH_PLUGIN, HEXMATCH_A, HEXMATCH_B,
HEXMATCH_SCREENSHOT.
"""
import os

from paraview import simple, servermanager

simple.LoadPlugin(os.environ["HEXMATCH_PLUGIN"], remote=False, ns=globals())
a = simple.XMLUnstructuredGridReader(FileName=[os.environ["HEXMATCH_A"]])
b = simple.XMLUnstructuredGridReader(FileName=[os.environ["HEXMATCH_B"]])
f = MatchInterface(InputA=a, InputB=b)  # noqa: F821 (the plugin defines it)
f.Modify = "A"
f.UpdatePipeline()
cells = servermanager.Fetch(f).GetNumberOfCells()
view = simple.GetActiveViewOrCreate("RenderView")
display = simple.Show(f, view)
simple.ColorBy(display, ("CELLS", "Modified"))
display.SetRepresentationType("Surface With Edges")
view.CameraPosition = [60, -50, 45]
view.CameraFocalPoint = [10.5, 12, 0]
view.CameraViewUp = [0, 0, 1]
simple.Render(view)
simple.SaveScreenshot(os.environ["HEXMATCH_SCREENSHOT"], view, ImageResolution=[800, 600])
with open(os.environ["HEXMATCH_SCREENSHOT"] + ".cells", "w") as out:
    out.write("%d\n" % cells)
