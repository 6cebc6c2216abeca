#!/usr/bin/python3
"""Renders a 2D space-mesh (its surface in R^3) with a fan of geodesics on it, offscreen.

    spacemesh generate --dim 2 blackhole --max-edge 0.4 -o bh2.vtu
    spacetrace fan bh2.vtu --from 9,-3 --dir -1,0.3 --spread 50 --count 21 -o fan.vtp
    /usr/bin/python3 scripts/render_fan_2d.py bh2.vtu fan.vtp docs/blackhole_2d_fan.png

The surface is drawn grey with its edges faint; the geodesics are tubes coloured by ray id.
"""
import sys

import vtk


def main(mesh_path, fan_path, out_path, size=(1200, 900)):
    mesh_reader = vtk.vtkXMLUnstructuredGridReader()
    mesh_reader.SetFileName(mesh_path)
    surface = vtk.vtkDataSetSurfaceFilter()
    surface.SetInputConnection(mesh_reader.GetOutputPort())
    normals = vtk.vtkPolyDataNormals()
    normals.SetInputConnection(surface.GetOutputPort())
    normals.SplittingOff()
    surface_mapper = vtk.vtkPolyDataMapper()
    surface_mapper.SetInputConnection(normals.GetOutputPort())
    surface_mapper.ScalarVisibilityOff()
    surface_actor = vtk.vtkActor()
    surface_actor.SetMapper(surface_mapper)
    surface_actor.GetProperty().SetColor(0.82, 0.84, 0.88)
    surface_actor.GetProperty().SetOpacity(0.9)
    edges = vtk.vtkExtractEdges()
    edges.SetInputConnection(surface.GetOutputPort())
    edge_mapper = vtk.vtkPolyDataMapper()
    edge_mapper.SetInputConnection(edges.GetOutputPort())
    edge_mapper.ScalarVisibilityOff()
    edge_actor = vtk.vtkActor()
    edge_actor.SetMapper(edge_mapper)
    edge_actor.GetProperty().SetColor(0.55, 0.58, 0.65)
    edge_actor.GetProperty().SetOpacity(0.25)

    fan_reader = vtk.vtkXMLPolyDataReader()
    fan_reader.SetFileName(fan_path)
    fan_reader.Update()
    tubes = vtk.vtkTubeFilter()
    tubes.SetInputConnection(fan_reader.GetOutputPort())
    tubes.SetRadius(0.045)
    tubes.SetNumberOfSides(10)
    fan_mapper = vtk.vtkPolyDataMapper()
    fan_mapper.SetInputConnection(tubes.GetOutputPort())
    fan_mapper.SetScalarModeToUsePointFieldData()
    fan_mapper.SelectColorArray("ray_id")
    rays = fan_reader.GetOutput().GetPointData().GetArray("ray_id").GetRange()
    fan_mapper.SetScalarRange(rays)
    lut = vtk.vtkLookupTable()
    lut.SetHueRange(0.0, 0.7)
    lut.Build()
    fan_mapper.SetLookupTable(lut)
    fan_actor = vtk.vtkActor()
    fan_actor.SetMapper(fan_mapper)

    renderer = vtk.vtkRenderer()
    renderer.SetBackground(1, 1, 1)
    for actor in (surface_actor, edge_actor, fan_actor):
        renderer.AddActor(actor)
    # From above the rim, so that the funnel's inside (where the geodesics bend) faces the eye.
    camera = renderer.GetActiveCamera()
    camera.SetFocalPoint(0, 0, 2)
    camera.SetPosition(8, -16, 24)
    camera.SetViewUp(0, 0, 1)
    renderer.ResetCamera()
    camera.Zoom(1.35)
    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.AddRenderer(renderer)
    window.SetSize(*size)
    window.Render()
    image = vtk.vtkWindowToImageFilter()
    image.SetInput(window)
    writer = vtk.vtkPNGWriter()
    writer.SetFileName(out_path)
    writer.SetInputConnection(image.GetOutputPort())
    writer.Write()


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit("usage: render_fan_2d.py MESH.vtu FAN.vtp OUT.png")
    main(*sys.argv[1:])
