# Renders the strong force network of a gcm run with ParaView, headless:
#
#   pvbatch scripts/render-force-network.py RUN_DIR OUT.png [--rho 0.8] [--rho-tolerance 0.01]
#       [--ratio 2.5] [--width 1000] [--wall-contacts] [--all-spheres]
#
# RUN_DIR/vtk must hold the ParaView series (gcm-export-vtk RUN_DIR, or a run with
# "output": {"vtk": true}); scripts/render-force-network.sh does that step too and starts
# pvbatch on a private Xvfb when there is no display. The picture, as the paper's network
# figure (Gonzalez & Cuitino, Fig. "Network of forces"): the frame whose relative density
# is nearest --rho, the particle-particle contacts whose force exceeds --ratio times the
# mean pair force f_av drawn as tubes between the centres, thicker and darker for larger
# forces (radius proportional to f / f_av, colour bar in f / f_av), the particles they join
# as translucent grey spheres, and the die: the lower punch as a floor, the far half of
# the die wall as a backdrop, the rims of both punches and the wall's silhouette as lines.
#
# Exits non-zero with a message when RUN_DIR is no run, has no exported frame within
# --rho-tolerance of --rho, or that frame has no contact above the ratio.
import argparse
import json
import math
import os
import re
import sys


def fail(message):
    sys.exit(f"render-force-network: {message}")


try:
    import numpy as np
    from paraview import servermanager
    from paraview.simple import (ColorBy, CreateView, GetColorTransferFunction, GetScalarBar,
                                 Glyph, PVTrivialProducer, Render, SaveScreenshot, Show, Text,
                                 Tube)
    from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray, vtk_to_numpy
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader, vtkXMLUnstructuredGridReader
except ImportError as error:
    fail(f"needs ParaView's Python (run it with pvbatch, or use render-force-network.sh): {error}")

KIND_PAIR, KIND_DIE_WALL = 0, 3  # the contacts' "kind" (gcm/io/vtk_writer.hpp)


def parse_arguments():
    parser = argparse.ArgumentParser(
        prog="render-force-network",
        description="Render the strong force network of a gcm run (one frame) as a PNG.")
    parser.add_argument("run_dir")
    parser.add_argument("out_png")
    parser.add_argument("--rho", type=float, default=0.8,
                        help="relative density: the exported frame nearest to it (default 0.8)")
    parser.add_argument("--rho-tolerance", type=float, default=0.01,
                        help="fail when that frame is further than this from --rho (default 0.01)")
    parser.add_argument("--ratio", type=float, default=2.5,
                        help="draw contacts with force > RATIO x mean force (default 2.5)")
    parser.add_argument("--width", type=int, default=1000,
                        help="image width, pixels (default 1000; the height follows the die)")
    parser.add_argument("--wall-contacts", "--all-contacts", action="store_true",
                        help="also draw strong particle-wall contacts (force > RATIO x mean "
                             "particle-wall force, as the paper normalises them)")
    parser.add_argument("--all-spheres", action="store_true",
                        help="draw every particle faintly, not only those of strong contacts")
    args = parser.parse_args()
    if not args.ratio > 0.0:
        parser.error("--ratio must be > 0")
    if not args.rho_tolerance >= 0.0:
        parser.error("--rho-tolerance must be >= 0")
    if args.width < 400 or args.width > 8000:
        parser.error("--width must be in [400, 8000]")
    return args


def series(vtk_dir, name):
    """{step: file} of the series NAME.pvd."""
    path = os.path.join(vtk_dir, f"{name}.pvd")
    try:
        with open(path, encoding="utf-8") as pvd:
            text = pvd.read()
    except OSError as error:
        fail(f"{path}: {error.strerror} (export the run first: gcm-export-vtk RUN_DIR)")
    return {int(step): os.path.join(vtk_dir, file)
            for step, file in re.findall(r'timestep="(\d+)"[^>]*file="([^"]+)"', text)}


def choose_frame(run, exported, args):
    frames = run.get("frames") or []
    if not frames:
        fail(f"{args.run_dir}: run.json lists no frame")
    candidates = [frame for frame in frames if frame["step"] in exported]
    if not candidates:
        fail(f"{args.run_dir}/vtk: none of the run's frames is exported (gcm-export-vtk RUN_DIR)")
    frame = min(candidates, key=lambda f: abs(f["relative_density"] - args.rho))
    if abs(frame["relative_density"] - args.rho) > args.rho_tolerance:
        nearest = min(frames, key=lambda f: abs(f["relative_density"] - args.rho))
        densities = [f["relative_density"] for f in frames]
        hint = ""
        if nearest["step"] not in exported:
            hint = (f"; step {nearest['step']} at {nearest['relative_density']:.4f} has no VTK "
                    f"files (export every frame: gcm-export-vtk RUN_DIR)")
        fail(f"{args.run_dir}: no frame within {args.rho_tolerance:g} of relative density "
             f"{args.rho:g}: the nearest exported one is step {frame['step']} at "
             f"{frame['relative_density']:.4f} (the run spans {min(densities):.4f} to "
             f"{max(densities):.4f}){hint}")
    return frame


def read_xml(reader_type, path):
    if not os.path.isfile(path):
        fail(f"{path}: missing (re-export the run: gcm-export-vtk RUN_DIR)")
    reader = reader_type()
    reader.SetFileName(path)
    reader.Update()
    data = reader.GetOutput()
    if data is None or data.GetNumberOfPoints() == 0:
        fail(f"{path}: not a readable VTK file, or empty")
    return data


def field(data, name, path):
    array = data.GetFieldData().GetArray(name)
    if array is None:
        fail(f"{path}: no field '{name}' (written by an older gcm? re-export the run)")
    return array.GetValue(0)


def cell_array(data, name, path):
    array = data.GetCellData().GetArray(name)
    if array is None:
        fail(f"{path}: no cell array '{name}' (written by an older gcm? re-export the run)")
    return vtk_to_numpy(array)


def polydata(points, lines=None, point_arrays=None, polygons=None):
    """vtkPolyData from an (n, 3) array, optional (m, k) connectivity and point arrays."""
    data = vtkPolyData()
    vtk_points = vtkPoints()
    vtk_points.SetData(numpy_to_vtk(np.ascontiguousarray(points, dtype=np.float64), deep=True))
    data.SetPoints(vtk_points)
    for cells, setter in ((lines, data.SetLines), (polygons, data.SetPolys)):
        if cells is None:
            continue
        cells = np.asarray(cells, dtype=np.int64)
        array = vtkCellArray()
        offsets = np.arange(0, cells.size + 1, cells.shape[1], dtype=np.int64)
        array.SetData(numpy_to_vtkIdTypeArray(offsets, deep=True),
                      numpy_to_vtkIdTypeArray(cells.ravel(), deep=True))
        setter(array)
    for name, values in (point_arrays or {}).items():
        array = numpy_to_vtk(np.ascontiguousarray(values, dtype=np.float64), deep=True)
        array.SetName(name)
        data.GetPointData().AddArray(array)
    return data


def producer(data):
    source = PVTrivialProducer()
    source.GetClientSideObject().SetOutput(data)
    source.UpdatePipeline()
    return source


def show_flat(view, source, colour, opacity=1.0, line_width=1.0):
    display = Show(source, view)
    display.ColorArrayName = ["POINTS", ""]
    display.AmbientColor = display.DiffuseColor = colour
    display.Ambient, display.Diffuse, display.Specular = 1.0, 0.0, 0.0
    display.Opacity = opacity
    display.LineWidth = line_width
    return display


def main():
    args = parse_arguments()
    out_dir = os.path.dirname(os.path.abspath(args.out_png))
    if not os.path.isdir(out_dir):
        fail(f"{args.out_png}: no such directory {out_dir}")
    manifest = os.path.join(args.run_dir, "run.json")
    try:
        with open(manifest, encoding="utf-8") as file:
            run = json.load(file)
    except (OSError, ValueError) as error:
        fail(f"{manifest}: {error}")
    vtk_dir = os.path.join(args.run_dir, "vtk")
    contact_files = series(vtk_dir, "contacts")
    particle_files = series(vtk_dir, "particles")
    wall_files = series(vtk_dir, "walls")
    exported = set(contact_files) & set(particle_files) & set(wall_files)
    frame = choose_frame(run, exported, args)
    step = frame["step"]

    contacts_path = contact_files[step]
    contacts = read_xml(vtkXMLUnstructuredGridReader, contacts_path)
    particles = read_xml(vtkXMLUnstructuredGridReader, particle_files[step])
    walls_path = wall_files[step]
    walls = read_xml(vtkXMLPolyDataReader, walls_path)
    die_radius = field(walls, "die_radius", walls_path)
    z_lower = field(walls, "z_lower", walls_path)
    z_upper = field(walls, "z_upper", walls_path)

    centres = vtk_to_numpy(particles.GetPoints().GetData()).astype(np.float64)
    radius_array = particles.GetPointData().GetArray("radius")
    if radius_array is None:
        fail(f"{particle_files[step]}: no point array 'radius'")
    radii = vtk_to_numpy(radius_array).astype(np.float64)
    mean_radius = float(radii.mean())
    points = vtk_to_numpy(contacts.GetPoints().GetData()).astype(np.float64)
    ends = vtk_to_numpy(contacts.GetCells().GetConnectivityArray()).reshape(-1, 2)
    force = cell_array(contacts, "force", contacts_path)
    kind = cell_array(contacts, "kind", contacts_path)
    partner = cell_array(contacts, "j", contacts_path)
    first = cell_array(contacts, "i", contacts_path)

    # f / f_av: pair forces over the mean pair force, wall forces over the mean wall force.
    pair = kind == KIND_PAIR
    if not pair.any() or not force[pair].mean() > 0.0:
        fail(f"step {step} (relative density {frame['relative_density']:.4f}) has no loaded "
             f"particle-particle contact: nothing to draw")
    mean_pair = float(force[pair].mean())
    ratio = np.zeros_like(force)
    ratio[pair] = force[pair] / mean_pair
    wall = ~pair
    if wall.any() and force[wall].mean() > 0.0:
        ratio[wall] = force[wall] / force[wall].mean()
    strong = (ratio > args.ratio) & (pair | args.wall_contacts)
    strong_pairs = int((strong & pair).sum())
    if not strong.any():
        fail(f"step {step}: no contact carries more than {args.ratio:g} x the mean force")

    # One line per strong contact, with points of its own: the tube's radius then varies
    # from contact to contact, not along a tube. It grows as (f / f_av)^1.5, from 0.12 R at
    # the threshold (up to 0.5 R): proportional to the force, the range drawn (2.5 to about
    # 5 f_av) would hardly show.
    line_points = points[ends[strong]].reshape(-1, 3)
    line_ratio = np.repeat(ratio[strong], 2)
    tube_radius = mean_radius * np.minimum(0.12 * (line_ratio / args.ratio) ** 1.5, 0.5)
    network = producer(polydata(line_points, lines=np.arange(line_points.shape[0]).reshape(-1, 2),
                                point_arrays={"f_over_f_av": line_ratio,
                                              "tube_radius": tube_radius}))
    tubes = Tube(Input=network, Scalars=["POINTS", "tube_radius"], VaryRadius="By Absolute Scalar",
                 Radius=1.0, NumberofSides=14, Capping=1)

    if args.all_spheres:
        shown = np.arange(centres.shape[0])
    else:
        shown = np.unique(np.concatenate([first[strong], partner[strong & pair]]))
    spheres = Glyph(Input=producer(polydata(centres[shown], point_arrays={"radius": radii[shown]})),
                    GlyphType="Sphere", ScaleArray=["POINTS", "radius"], ScaleFactor=2.0,
                    GlyphMode="All Points", OrientationArray=["POINTS", "No orientation array"])
    spheres.GlyphType.ThetaResolution = 20
    spheres.GlyphType.PhiResolution = 14

    # Camera: parallel projection from ELEVATION above the horizontal, turned by AZIMUTH
    # about the die axis. The die (diameter 2R, height H) then spans 2R across and
    # H cos(e) + 2R sin(e) up; the image adds a margin, the colour bar on the right and
    # the caption on top.
    elevation, azimuth = math.radians(30.0), math.radians(15.0)
    towards_camera = np.array([math.sin(azimuth) * math.cos(elevation),
                               -math.cos(azimuth) * math.cos(elevation), math.sin(elevation)])
    right = np.array([math.cos(azimuth), math.sin(azimuth), 0.0])
    screen_up = np.cross(towards_camera, right)
    height = z_upper - z_lower

    # The die: the far half of the wall (seen from inside, behind the bed) as a backdrop,
    # the lower punch as a floor, the rims of both punches and the wall's silhouette.
    segments = 180
    far_side = math.atan2(-towards_camera[1], -towards_camera[0])
    angles = far_side + np.linspace(-0.5 * math.pi, 0.5 * math.pi, segments + 1)
    ring = np.stack([die_radius * np.cos(angles), die_radius * np.sin(angles)], axis=1)
    count = ring.shape[0]
    # The backdrop a little outside the wall and the floor a little below the punch, so that
    # the rims in front of them do not flicker with them in the depth test.
    ring = 1.004 * ring
    floor_z = z_lower - 0.004 * die_radius
    backdrop_points = np.vstack([np.column_stack([ring, np.full(count, floor_z)]),
                                 np.column_stack([ring, np.full(count, z_upper)])])
    quads = [[k, k + 1, count + k + 1, count + k] for k in range(count - 1)]
    backdrop = producer(polydata(backdrop_points, polygons=quads))
    full = np.linspace(0.0, 2.0 * math.pi, 2 * segments + 1)[:-1]
    circle = np.stack([die_radius * np.cos(full), die_radius * np.sin(full)], axis=1)
    floor_points = np.vstack([[0.0, 0.0, floor_z],
                              np.column_stack([circle, np.full(len(full), floor_z)])])
    fan = [[0, 1 + k, 1 + (k + 1) % len(full)] for k in range(len(full))]
    floor = producer(polydata(floor_points, polygons=fan))
    rim_lines = []
    rim_points = []
    for z in (z_lower, z_upper):
        base = len(rim_points)
        rim_points += [[x, y, z] for x, y in circle]
        rim_lines += [[base + k, base + (k + 1) % len(full)] for k in range(len(full))]
    for side in (-1.0, 1.0):  # the wall's silhouette: where the view grazes the cylinder
        base = len(rim_points)
        x, y = side * die_radius * right[0], side * die_radius * right[1]
        rim_points += [[x, y, z_lower], [x, y, z_upper]]
        rim_lines.append([base, base + 1])
    outline = producer(polydata(np.array(rim_points), lines=rim_lines))

    # Image size: the scene scaled to the width left of the colour bar, plus a band on top
    # for the three caption lines (a fixed height in pixels).
    scene_width = 2.0 * die_radius * 1.06
    scene_height = (height * math.cos(elevation) + 2.0 * die_radius * math.sin(elevation)) * 1.1
    # The caption's font follows the width (15 points at 1000 pixels: three lines fit).
    font_size = max(8, round(15 * args.width / 1000))
    bar_fraction, caption_pixels = 0.15, round(4.8 * font_size)
    pixels_per_metre = args.width * (1.0 - bar_fraction) / scene_width
    size = [args.width, int(round(scene_height * pixels_per_metre)) + caption_pixels]
    size[1] += size[1] % 2
    image_width_world = args.width / pixels_per_metre
    image_height_world = size[1] / pixels_per_metre

    view = CreateView("RenderView")
    view.ViewSize = size
    view.OrientationAxesVisibility = 0
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0
    view.Background = [1.0, 1.0, 1.0]
    view.EnableRenderOnInteraction = 0
    if hasattr(view, "UseFXAA"):
        view.UseFXAA = 0

    show_flat(view, floor, [0.90, 0.91, 0.93])
    show_flat(view, backdrop, [0.955, 0.96, 0.97])
    show_flat(view, outline, [0.30, 0.30, 0.33], line_width=2.0)
    sphere_display = show_flat(view, spheres, [0.60, 0.64, 0.70])
    # Translucent: the network inside shows through. Flat (unlit) discs shade thousands of
    # spheres no better than they are outlined, and compress far better.
    sphere_display.Opacity = 0.05 if args.all_spheres else 0.15

    tube_display = Show(tubes, view)
    ColorBy(tube_display, ("POINTS", "f_over_f_av"))
    tube_display.Specular = 0.3
    colours = GetColorTransferFunction("f_over_f_av")
    top = max(float(ratio[strong].max()), args.ratio * 1.05)
    # Gold to red to dark violet: every tube, the weakest drawn too, keeps a strong colour
    # against the white and grey; darker is stronger, as thickness is.
    stops = [(0.0, (0.96, 0.72, 0.18)), (0.35, (0.91, 0.39, 0.13)), (0.7, (0.66, 0.09, 0.26)),
             (1.0, (0.22, 0.03, 0.30))]
    colours.RGBPoints = [value for t, rgb in stops
                         for value in (args.ratio + t * (top - args.ratio), *rgb)]
    colours.ColorSpace = "Lab"
    colours.AutomaticRescaleRangeMode = "Never"
    bar = GetScalarBar(colours, view)
    bar.Title = "f / f_av"
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0.1, 0.1, 0.1]
    bar.TitleFontSize, bar.LabelFontSize = round(1.2 * font_size), font_size
    bar.AutomaticLabelFormat = 0
    bar.LabelFormat = "%-#.1f"
    bar.RangeLabelFormat = "%-#.2f"
    bar.WindowLocation = "Any Location"
    bar.Position = [0.885, 0.10]
    bar.ScalarBarLength = 0.62
    bar.ScalarBarThickness = 14
    tube_display.SetScalarBarVisibility(view, True)

    config = run.get("config", {})
    particles_config = config.get("particles", {})
    law = config.get("law", {}).get("type", "?")
    materials = particles_config.get("materials") or [{}]
    nu = materials[0].get("poisson_ratio")
    described = f"{centres.shape[0]} spheres, {law}" + (f", nu = {nu:g}" if nu is not None else "")
    considered = len(force) if args.wall_contacts else int(pair.sum())
    if args.wall_contacts:
        which = "pair and wall contacts"
        average = f"f_av = {mean_pair:.3g} N, the mean pair force; walls: the mean wall force"
    else:
        which = "pair contacts"
        average = f"f_av = {mean_pair:.3g} N, the mean pair force"
    lines = [
        f"Strong force network, relative density {frame['relative_density']:.3f} "
        f"(step {step}; {described})",
        f"{int(strong.sum())} of {considered} {which} carry f > {args.ratio:g} f_av "
        f"({average}); thicker, darker: larger f",
        ("all particles drawn faintly" if args.all_spheres else
         f"grey: the {len(shown)} particles they join") +
        "; lower punch shaded, die wall and upper punch outlined",
    ]
    caption = Text(Text="\n".join(lines))
    caption_display = Show(caption, view)
    caption_display.WindowLocation = "Upper Center"
    caption_display.FontSize = font_size
    caption_display.Justification = "Center"
    caption_display.Color = [0.1, 0.1, 0.1]

    # Aim right of and above the die's centre: the die then sits left of the colour bar and
    # below the caption.
    shift_right = 0.5 * (image_width_world - scene_width)
    shift_up = 0.5 * (image_height_world - scene_height)
    centre = np.array([0.0, 0.0, 0.5 * (z_lower + z_upper)])
    focal = centre + right * shift_right + screen_up * shift_up
    distance = 10.0 * max(2.0 * die_radius, height)
    Render(view)  # the first render resets the camera to the data: place it afterwards
    view.CameraParallelProjection = 1
    view.CameraFocalPoint = focal.tolist()
    view.CameraPosition = (focal + distance * towards_camera).tolist()
    view.CameraViewUp = screen_up.tolist()
    view.CameraParallelScale = 0.5 * image_height_world
    Render(view)
    SaveScreenshot(args.out_png, view, ImageResolution=size, TransparentBackground=0,
                   CompressionLevel="9")
    if not os.path.isfile(args.out_png) or os.path.getsize(args.out_png) == 0:
        fail(f"{args.out_png}: ParaView wrote no image")
    print(f"render-force-network: {args.out_png}: step {step}, relative density "
          f"{frame['relative_density']:.4f}, {strong_pairs} strong pair contacts, "
          f"{os.path.getsize(args.out_png) // 1024} kB, {size[0]} x {size[1]} px")


main()
