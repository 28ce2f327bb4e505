# Renders the strong force network of a gcm run with ParaView, headless:
#
#   pvbatch scripts/render-force-network.py RUN_DIR OUT.png [--rho 0.8] [--ratio 2.5]
#                                           [--width 1000] [--all-contacts]
#
# RUN_DIR/vtk must hold the ParaView series (gcm-export-vtk RUN_DIR, or a run with
# "output": {"vtk": true}); scripts/render-force-network.sh does both steps and starts
# pvbatch under xvfb-run when there is no display. The picture: the frame whose
# relative density is nearest --rho, the spheres as faint translucent glyphs, the die
# outline, and the particle-particle contacts carrying more than --ratio times the mean
# pair force as thick tubes coloured by that force (as in the paper's network figure).
# --all-contacts also draws the strong wall contacts (lines from centre to the wall).
import argparse
import json
import math
import os
import re
import sys

from paraview.simple import (
    ColorBy,
    CreateView,
    ExtractSurface,
    FeatureEdges,
    GetColorTransferFunction,
    GetScalarBar,
    Glyph,
    PVDReader,
    Render,
    SaveScreenshot,
    Show,
    Text,
    Threshold,
    Tube,
)
from paraview import servermanager


def parse_arguments():
    parser = argparse.ArgumentParser(description="Render the strong force network of a gcm run.")
    parser.add_argument("run_dir")
    parser.add_argument("out_png")
    parser.add_argument("--rho", type=float, default=0.8, help="relative density (nearest frame)")
    parser.add_argument("--ratio", type=float, default=2.5,
                        help="draw contacts with force > RATIO x mean pair force")
    parser.add_argument("--width", type=int, default=1000,
                        help="image width, pixels (the height follows the die's shape)")
    parser.add_argument("--all-contacts", action="store_true",
                        help="also draw strong particle-wall contacts")
    return parser.parse_args()


def exported_steps(vtk_dir):
    """Steps listed in contacts.pvd (the frames that have VTK files)."""
    with open(os.path.join(vtk_dir, "contacts.pvd"), encoding="utf-8") as series:
        return {int(step) for step in re.findall(r'timestep="(\d+)"', series.read())}


def nearest_frame(run_dir, vtk_dir, rho):
    with open(os.path.join(run_dir, "run.json"), encoding="utf-8") as manifest:
        frames = json.load(manifest)["frames"]
    steps = exported_steps(vtk_dir)
    candidates = [frame for frame in frames if frame["step"] in steps]
    if not candidates:
        sys.exit(f"render-force-network: {vtk_dir}: no exported frame (run gcm-export-vtk)")
    return min(candidates, key=lambda frame: abs(frame["relative_density"] - rho))


def field_value(source, name):
    return servermanager.Fetch(source).GetFieldData().GetArray(name).GetValue(0)


def main():
    args = parse_arguments()
    vtk_dir = os.path.join(args.run_dir, "vtk")
    frame = nearest_frame(args.run_dir, vtk_dir, args.rho)
    step = frame["step"]
    if abs(frame["relative_density"] - args.rho) > 0.01:
        print(f"render-force-network: no frame at relative density {args.rho:g}; the nearest "
              f"exported one is step {step} at {frame['relative_density']:.4f}", file=sys.stderr)
    time = float(step)  # the series' timestep is the load step

    particles = PVDReader(FileName=os.path.join(vtk_dir, "particles.pvd"))
    contacts = PVDReader(FileName=os.path.join(vtk_dir, "contacts.pvd"))
    walls = PVDReader(FileName=os.path.join(vtk_dir, "walls.pvd"))
    for reader in (particles, contacts, walls):
        reader.UpdatePipeline(time)
    die_radius = field_value(walls, "die_radius")
    z_lower = field_value(walls, "z_lower")
    z_upper = field_value(walls, "z_upper")
    mean_force = field_value(contacts, "mean_pair_force")
    radius_range = particles.PointData["radius"].GetRange()
    mean_radius = 0.5 * (radius_range[0] + radius_range[1])

    strong = Threshold(Input=contacts, Scalars=["CELLS", "force_ratio"],
                       ThresholdMethod="Above Upper Threshold", UpperThreshold=args.ratio)
    if not args.all_contacts:
        strong = Threshold(Input=strong, Scalars=["CELLS", "kind"], ThresholdMethod="Between",
                           LowerThreshold=0, UpperThreshold=0)
    strong.UpdatePipeline(time)
    strong_count = servermanager.Fetch(strong).GetNumberOfCells()
    total_count = servermanager.Fetch(contacts).GetNumberOfCells()
    # Tubes keep the cell data of their line, so each tube shows its contact's force.
    tubes = Tube(Input=ExtractSurface(Input=strong), Radius=0.22 * mean_radius,
                 NumberofSides=12, Capping=1)

    # Sphere glyphs have radius 0.5: scaling by 2 r gives the particle's size.
    spheres = Glyph(Input=particles, GlyphType="Sphere", ScaleArray=["POINTS", "radius"],
                    ScaleFactor=2.0, GlyphMode="All Points",
                    OrientationArray=["POINTS", "No orientation array"])
    spheres.GlyphType.ThetaResolution = 14
    spheres.GlyphType.PhiResolution = 10
    outline = FeatureEdges(Input=walls, BoundaryEdges=0, FeatureEdges=1, NonManifoldEdges=0,
                           ManifoldEdges=0, FeatureAngle=30.0)

    # Parallel projection from 20 degrees above the mid-plane: the die (diameter 2R, height
    # H) then spans 2R across and H cos(20) + 2R sin(20) up. The image is sized to that,
    # with a margin, room on the right for the colour bar and on top for the caption.
    height = z_upper - z_lower
    elevation = math.radians(20.0)
    scene_width = 2.0 * die_radius * 1.08
    scene_height = (height * math.cos(elevation) + 2.0 * die_radius * math.sin(elevation)) * 1.08
    bar_fraction, caption_fraction = 0.2, 0.1
    image_width_world = scene_width / (1.0 - bar_fraction)
    image_height_world = scene_height / (1.0 - caption_fraction)
    size = [args.width, max(200, int(args.width * image_height_world / image_width_world))]
    view = CreateView("RenderView")
    view.ViewSize = size
    view.OrientationAxesVisibility = 0
    view.Background = [1.0, 1.0, 1.0]
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0
    view.EnableRenderOnInteraction = 0
    view.ViewTime = time

    sphere_display = Show(spheres, view)
    ColorBy(sphere_display, None)
    sphere_display.AmbientColor = sphere_display.DiffuseColor = [0.62, 0.66, 0.72]
    # Unlit: each sphere a flat translucent disc. The shading of thousands of overlapping
    # translucent spheres adds little to the picture but doubles the size of the PNG.
    sphere_display.Ambient, sphere_display.Diffuse = 1.0, 0.0
    # A line of sight crosses about N^(1/3) spheres: this opacity leaves the far side of
    # the bed, and the network inside it, visible for small and large beds alike.
    sphere_count = servermanager.Fetch(particles).GetNumberOfPoints()
    sphere_display.Opacity = min(0.15, max(0.01, 0.5 / max(1.0, sphere_count) ** (1.0 / 3.0)))

    wall_display = Show(outline, view)
    ColorBy(wall_display, None)
    wall_display.AmbientColor = wall_display.DiffuseColor = [0.25, 0.25, 0.25]
    wall_display.LineWidth = 2.0

    if strong_count > 0:  # an empty Tube output has no force array to colour by
        tube_display = Show(tubes, view)
        ColorBy(tube_display, ("CELLS", "force"))
        colours = GetColorTransferFunction("force")
        colours.ApplyPreset("Inferno (matplotlib)", True)
        colours.InvertTransferFunction()  # dark = strong on a white background
        force_range = tubes.CellData["force"].GetRange()
        # The palest fifth of the map would vanish against the grey spheres: the map
        # starts below the weakest drawn force so that every tube keeps some colour.
        spread = force_range[1] - force_range[0]
        colours.RescaleTransferFunction(force_range[0] - 0.25 * spread, force_range[1])
        bar = GetScalarBar(colours, view)
        bar.Title = "contact force P (N)"
        bar.ComponentTitle = ""
        bar.TitleColor = bar.LabelColor = [0.1, 0.1, 0.1]
        bar.RangeLabelFormat = "%-#.2e"
        bar.WindowLocation = "Any Location"
        bar.Position = [0.84, 0.1]
        bar.ScalarBarLength = 0.7
        tube_display.SetScalarBarVisibility(view, True)

    caption = Text(Text=(
        f"relative density {frame['relative_density']:.3f} (step {step}): "
        f"{strong_count} of {total_count} contacts carry > {args.ratio:g} x mean pair force "
        f"({mean_force:.2e} N)"))
    caption_display = Show(caption, view)
    caption_display.WindowLocation = "Upper Center"
    caption_display.FontSize = 14
    caption_display.Color = [0.1, 0.1, 0.1]

    # The camera looks at a point right of and above the die's centre, which puts the die
    # left of the colour bar and below the caption.
    azimuth = math.radians(15.0)
    towards_camera = [math.sin(azimuth) * math.cos(elevation),
                      -math.cos(azimuth) * math.cos(elevation), math.sin(elevation)]
    right = [math.cos(azimuth), math.sin(azimuth), 0.0]
    screen_up = [-math.sin(elevation) * math.sin(azimuth),
                 math.sin(elevation) * math.cos(azimuth), math.cos(elevation)]
    shift_right = 0.5 * (image_width_world - scene_width)
    shift_up = 0.5 * (image_height_world - scene_height)
    focal = [right[k] * shift_right + screen_up[k] * shift_up for k in range(3)]
    focal[2] += 0.5 * (z_lower + z_upper)
    distance = 10.0 * max(2.0 * die_radius, height)
    # The first Render resets the camera to fit the data: render once, then place it.
    Render(view)
    view.CameraParallelProjection = 1
    view.CameraFocalPoint = focal
    view.CameraPosition = [focal[k] + distance * towards_camera[k] for k in range(3)]
    view.CameraViewUp = screen_up
    view.CameraParallelScale = 0.5 * image_height_world
    Render(view)
    SaveScreenshot(args.out_png, view, ImageResolution=size, TransparentBackground=0,
                   CompressionLevel="9")
    print(f"render-force-network: {args.out_png}: step {step}, relative density "
          f"{frame['relative_density']:.4f}, {strong_count} strong contacts")


main()
