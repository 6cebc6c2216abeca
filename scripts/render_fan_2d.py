#!/usr/bin/python3
"""Renders a 2D space-mesh (its surface in R^3) with geodesics on it, offscreen.

    spacemesh generate --dim 2 blackhole --max-edge 0.4 -o bh2.vtu
    spacetrace fan bh2.vtu --from 9,-3 --dir -1,0.3 --spread 50 --count 21 -o fan.vtp
    /usr/bin/python3 scripts/render_fan_2d.py bh2.vtu fan.vtp docs/blackhole_2d_fan.png

The surface is drawn grey with its edges faint; the geodesics are tubes coloured by ray id, or,
with several line files (e.g. one `spacetrace path` each), by file. --camera, --focal, --zoom and
--tube set the view for other surfaces (scripts/render_2d_pictures.sh makes the README's).
"""
import argparse
import colorsys

import vtk


def vector(text):
    return [float(v) for v in text.split(",")]


def line_actor(path, tube, hue=None):
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    tubes = vtk.vtkTubeFilter()
    tubes.SetInputConnection(reader.GetOutputPort())
    tubes.SetRadius(tube)
    tubes.SetNumberOfSides(10)
    mapper = vtk.vtkPolyDataMapper()
    mapper.SetInputConnection(tubes.GetOutputPort())
    actor = vtk.vtkActor()
    actor.SetMapper(mapper)
    if hue is not None:
        mapper.ScalarVisibilityOff()
        actor.GetProperty().SetColor(*colorsys.hsv_to_rgb(hue, 0.85, 0.85))
        return actor
    mapper.SetScalarModeToUsePointFieldData()
    mapper.SelectColorArray("ray_id")
    mapper.SetScalarRange(reader.GetOutput().GetPointData().GetArray("ray_id").GetRange())
    lut = vtk.vtkLookupTable()
    lut.SetHueRange(0.0, 0.7)
    lut.Build()
    mapper.SetLookupTable(lut)
    return actor


def main(mesh_path, line_paths, out_path, camera_at=(8, -16, 24), focal=(0, 0, 2), zoom=1.35,
         tube=0.045, size=(1200, 900)):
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

    if len(line_paths) == 1:
        line_actors = [line_actor(line_paths[0], tube)]
    else:
        line_actors = [line_actor(p, tube, 0.7 * i / (len(line_paths) - 1))
                       for i, p in enumerate(line_paths)]

    renderer = vtk.vtkRenderer()
    renderer.SetBackground(1, 1, 1)
    for actor in [surface_actor, edge_actor] + line_actors:
        renderer.AddActor(actor)
    # The default: from above the rim, so that the funnel's inside (where the geodesics bend)
    # faces the eye.
    camera = renderer.GetActiveCamera()
    camera.SetFocalPoint(*focal)
    camera.SetPosition(*camera_at)
    camera.SetViewUp(0, 0, 1)
    renderer.ResetCamera()
    camera.Zoom(zoom)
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
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mesh", help="2D space-mesh .vtu")
    parser.add_argument("lines", nargs="+", help="geodesics .vtp (fan or path), then OUT.png")
    parser.add_argument("--camera", type=vector, default=[8, -16, 24], help="camera position X,Y,Z")
    parser.add_argument("--focal", type=vector, default=[0, 0, 2], help="focal point X,Y,Z")
    parser.add_argument("--zoom", type=float, default=1.35)
    parser.add_argument("--tube", type=float, default=0.045, help="tube radius of the geodesics")
    args = parser.parse_args()
    if len(args.lines) < 2:
        parser.error("needs at least one .vtp and the output .png")
    main(args.mesh, args.lines[:-1], args.lines[-1], args.camera, args.focal, args.zoom,
         args.tube)
