"""Run inside the ParaView GUI (paraview --script=test_gui_toolbar.py --exit, under Xvfb).

The "Hex Mesh" toolbar's Match Interface action, pressed as a user would (through PyQt5 on
ParaView's own Qt): with two sources selected in the Pipeline Browser it creates a
MatchInterface filter whose InputA is the source made first and InputB the other; with one
selected, it opens a message box saying to select two, and creates nothing. Results go to
HEXMATCH_RESULT (one "ok ..." or "FAIL ..." line each); arguments through the environment:
HEXMATCH_PLUGIN, HEXMATCH_A, HEXMATCH_B, HEXMATCH_RESULT.
"""
import os

from paraview import simple, servermanager

out = open(os.environ["HEXMATCH_RESULT"], "w")


def check(condition, what):
    out.write(("ok    " if condition else "FAIL  ") + what + "\n")
    out.flush()


simple.LoadPlugin(os.environ["HEXMATCH_PLUGIN"], remote=False, ns=globals())
from PyQt5.QtWidgets import QApplication, QMessageBox, QToolBar  # noqa: E402

app = QApplication.instance()
bars = [b for w in app.topLevelWidgets() for b in w.findChildren(QToolBar)
        if b.windowTitle() == "Hex Mesh"]
check(len(bars) == 1, "the GUI has one 'Hex Mesh' toolbar")
actions = [a for a in bars[0].actions() if a.objectName() == "actionHexMatchInterface"]
check(len(actions) == 1 and actions[0].text() == "Match Interface",
      "the toolbar has the action 'Match Interface'")
action = actions[0]

a = simple.XMLUnstructuredGridReader(FileName=[os.environ["HEXMATCH_A"]])
b = simple.XMLUnstructuredGridReader(FileName=[os.environ["HEXMATCH_B"]])
selection = (servermanager.vtkSMProxyManager.GetProxyManager().GetActiveSessionProxyManager()
             .GetSelectionModel("ActiveSources"))


def matches():
    return [p for p in simple.GetSources().values() if p.GetXMLName() == "MatchInterface"]


def boxes():
    return [w for w in app.topLevelWidgets() if isinstance(w, QMessageBox) and w.isVisible()]


# Two sources selected, B clicked first: A is still the source made first.
selection.Select(b.SMProxy, selection.CLEAR_AND_SELECT)
selection.Select(a.SMProxy, selection.SELECT)
action.trigger()
made = matches()
check(len(made) == 1, "two sources selected: the action creates one MatchInterface")
if made:
    f = made[0]
    check(f.InputA == a, "InputA is the source made first (though clicked second)")
    check(f.InputB == b, "InputB is the other")
    f.Modify = "A"
    f.UpdatePipeline()
    n = servermanager.Fetch(f).GetNumberOfCells()
    check(n == int(os.environ["HEXMATCH_WANT"]), "applied, it gives the CLI's %s hexes (%d)"
          % (os.environ["HEXMATCH_WANT"], n))
check(not boxes(), "no message box when two are selected")

# One source selected: a message box, no filter.
selection.Select(a.SMProxy, selection.CLEAR_AND_SELECT)
action.trigger()
shown = boxes()
check(len(shown) == 1 and "select exactly two sources" in shown[0].text()
      and "1 selected" in shown[0].text(),
      "one source selected: a message box says to select two (%r)"
      % (shown[0].text() if shown else None))
for box in shown:
    box.close()
check(len(matches()) == 1, "one source selected: no second MatchInterface")
out.write("done\n")
out.close()
