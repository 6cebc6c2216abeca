"""Headless ParaView view of a spacemesh .vtu.

The equatorial slice z = 0 of the chart is a 2D surface; its R^4 embedding has x, y and w free
(z = 0 by symmetry), so drawing the slice at (X, Y, W) shows the space's shape: Flamm's funnel for
the black hole, the double funnel of the wormhole. Edges are the slice through the tets.

Run with: xvfb-run -a pvpython tools/paraview_screenshot.py MESH.vtu OUT.png [CAMERA_X,Y,Z]
Debian 12's paraview package conflicts with libvtk9-dev, so this is a documentation step run by
hand (see README), not part of the build or CI.
"""
import sys

from paraview.simple import (ColorBy, GetActiveViewOrCreate, GetColorTransferFunction,
                             OpenDataFile, ProgrammableFilter, Render, SaveScreenshot, Show, Slice)

mesh_path, out_path = sys.argv[1], sys.argv[2]
reader = OpenDataFile(mesh_path)
equator = Slice(Input=reader)
equator.SliceType = "Plane"
equator.SliceType.Origin = [0.0, 0.0, 0.0]
equator.SliceType.Normal = [0.0, 0.0, 1.0]

lift = ProgrammableFilter(Input=equator)
lift.Script = """
import numpy as np
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
source = self.GetInput()
out = self.GetOutput()
out.ShallowCopy(source)
e = vtk_to_numpy(source.GetPointData().GetArray("embedding"))
points = vtkPoints()
points.SetData(numpy_to_vtk(np.ascontiguousarray(e[:, [0, 1, 3]]), deep=1))
out.SetPoints(points)
"""

view = GetActiveViewOrCreate("RenderView")
view.ViewSize = [1200, 900]
view.OrientationAxesVisibility = 1
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass
view.Background = [1, 1, 1]
display = Show(lift, view)
display.SetRepresentationType("Surface With Edges")
display.EdgeColor = [0.1, 0.1, 0.1]
ColorBy(display, ("POINTS", "w"))
GetColorTransferFunction("w").ApplyPreset("Cool to Warm", True)
display.SetScalarBarVisibility(view, True)

view.CameraPosition = [30.0, -34.0, 16.0] if len(sys.argv) < 4 else [float(v) for v in sys.argv[3].split(",")]
view.CameraFocalPoint = [0.0, 0.0, 0.0]
view.CameraViewUp = [0.0, 0.0, 1.0]
view.ResetCamera()
Render(view)
SaveScreenshot(out_path, view, ImageResolution=[1200, 900])
print(f"wrote {out_path}")
