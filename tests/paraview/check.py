# SPDX-License-Identifier: GPL-3.0-or-later
"""Open a short trisurf run in ParaView as a user would, and check what ParaView sees.

Run with ParaView's pvpython (.ci/paraview.sh does both):

    pvpython check.py RUNDIR MCSWEEPS INITITER ITERATIONS [absent-array ...]   (no X server needed)
    xvfb-run -a pvpython check.py --picture RUNDIR PNG                          (rendering needs X)

The picture is a separate run so that a failure of the X connection (which aborts pvpython now and
then under xvfb-run on a loaded host) can be retried without repeating the data checks.

Checks, for RUNDIR/output.pvd:
  - the time values are the sweeps done, (inititer + 1 + k) * mcsweeps for snapshot k, and each
    snapshot's FieldData TimeValue and sweeps equal its time (a VTU opened alone has that time too);
    iteration is inititer + k;
  - the species names are a String array in the FieldData;
  - the point arrays a user colours by are there (species, cluster_id, normal, ...), the named absent
    ones are not, and the file declares Scalars="species" and Normals="normal";
  - ParaView's Generate Surface Normals, from the triangles' winding, agree with the file's `normal`
    (outward): dot product > 0 at >= 99 % of the points of every snapshot;
  - with --picture: a rendering of the last snapshot, coloured by the default array, is written to
    PNG and is not a blank image.
Prints one line per check; exits 1 at the first failure ("FAIL: ..."), 0 if all pass.
"""
import os
import sys

from paraview import servermanager as sm
from paraview.simple import (Calculator, ExtractCellsByType, ExtractSurface, GenerateSurfaceNormals,
                             GetActiveViewOrCreate, OpenDataFile, Render, SaveScreenshot, Show)


def fail(msg):
    print("FAIL: " + msg, flush=True)
    sys.exit(1)


def ok(msg):
    print("ok: " + msg, flush=True)


def field(data, name):
    a = data.GetFieldData().GetAbstractArray(name)
    if a is None:
        fail("snapshot has no FieldData array '%s'" % name)
    return a


def main(argv):
    if len(argv) == 4 and argv[1] == "--picture":
        picture(argv[2], argv[3])
        return
    if len(argv) < 5:
        fail("usage: check.py RUNDIR MCSWEEPS INITITER ITERATIONS [absent-array ...] | --picture RUNDIR PNG")
    rundir = argv[1]
    mcsweeps, inititer, iterations = int(argv[2]), int(argv[3]), int(argv[4])
    absent = argv[5:]
    expect = [float((inititer + 1 + k) * mcsweeps) for k in range(iterations)]

    reader = OpenDataFile(os.path.join(rundir, "output.pvd"))
    if reader is None:
        fail("ParaView cannot open %s/output.pvd" % rundir)
    times = list(reader.TimestepValues)
    if times != expect:
        fail("time values %s, expected the sweeps done %s" % (times, expect))
    ok("time values are the sweeps done: %s" % times)
    single = OpenDataFile(os.path.join(rundir, "timestep_000000.vtu"))
    st = single.TimestepValues
    st = list(st) if hasattr(st, "__len__") else [st]
    if st != expect[:1]:
        fail("timestep_000000.vtu opened alone has time %s, expected %s (FieldData TimeValue)" % (st, expect[:1]))
    ok("a snapshot opened alone has its time: %s" % st)

    # normals: triangles only (the bonds are line cells), then ParaView's own normals from the winding
    tris = ExtractCellsByType(Input=reader)
    tris.CellTypes = ["Triangle"]
    surf = ExtractSurface(Input=tris)
    ours = Calculator(Input=surf)  # a plain copy of `normal`: the normals filter drops the declared one
    ours.Function = "normal"
    ours.ResultArrayName = "ours"
    gen = GenerateSurfaceNormals(Input=ours)
    gen.Splitting = 0
    gen.ComputeCellNormals = 0

    want = ["species", "cluster_id", "normal", "spontaneous_curvature", "type", "mean_curvature",
            "bending_energy", "vertex_area", "curvature"]
    for k, t in enumerate(times):
        reader.UpdatePipeline(t)
        data = sm.Fetch(reader)
        pd = data.GetPointData()
        names = [pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())]
        missing = [n for n in want if n not in names]
        if missing:
            fail("time %g: point arrays %s missing (have %s)" % (t, missing, names))
        present = [n for n in absent if n in names or data.GetCellData().GetArray(n) is not None]
        if present:
            fail("time %g: arrays %s should be left out for this tape" % (t, present))
        if pd.GetScalars() is None or pd.GetScalars().GetName() != "species":
            fail("time %g: the default scalars are not 'species'" % t)
        if pd.GetNormals() is None or pd.GetNormals().GetName() != "normal":
            fail("time %g: 'normal' is not the Normals attribute" % t)
        tv = field(data, "TimeValue").GetTuple1(0)
        sw = field(data, "sweeps").GetTuple1(0)
        it = field(data, "iteration").GetTuple1(0)
        if tv != t or sw != t or it != inititer + k:
            fail("time %g: FieldData TimeValue %g, sweeps %g, iteration %g (expected %g, %g, %d)"
                 % (t, tv, sw, it, t, t, inititer + k))
        sn = field(data, "species_names")
        species = [sn.GetValue(i) for i in range(sn.GetNumberOfValues())]
        if not species or species[0] != "membrane":
            fail("time %g: species_names %s" % (t, species))
        cid = pd.GetArray("cluster_id")
        sp = pd.GetArray("species")
        bad = [i for i in range(data.GetNumberOfPoints())
               if (sp.GetTuple1(i) == 0) != (cid.GetTuple1(i) == -1)]
        if bad:
            fail("time %g: cluster_id is -1 exactly at the bare vertices, not at %d points" % (t, len(bad)))

        gen.UpdatePipeline(t)
        g = sm.Fetch(gen)
        gn, on = g.GetPointData().GetArray("Normals"), g.GetPointData().GetArray("ours")
        if gn is None or on is None:
            fail("time %g: no generated normals" % t)
        n = g.GetNumberOfPoints()
        agree = sum(1 for i in range(n)
                    if sum(a * b for a, b in zip(gn.GetTuple3(i), on.GetTuple3(i))) > 0)
        if n != data.GetNumberOfPoints() or agree < 0.99 * n:
            fail("time %g: ParaView's normals agree with `normal` at %d of %d points" % (t, agree, n))
        ok("time %g: arrays, FieldData (species %s), normals agree at %d of %d points"
           % (t, species, agree, n))



def picture(rundir, png):
    reader = OpenDataFile(os.path.join(rundir, "output.pvd"))
    if reader is None:
        fail("ParaView cannot open %s/output.pvd" % rundir)
    times = list(reader.TimestepValues)
    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = [640, 480]
    view.ViewTime = times[-1]
    disp = Show(reader, view)
    colour = list(disp.ColorArrayName)
    if colour[-1] != "species":
        fail("a new display is coloured by %s, not species" % colour)
    view.ResetCamera()
    Render(view)
    SaveScreenshot(png, view, ImageResolution=[640, 480])
    if not os.path.exists(png) or os.path.getsize(png) == 0:
        fail("no picture written to %s" % png)
    from vtkmodules.vtkIOImage import vtkPNGReader
    r = vtkPNGReader()
    r.SetFileName(png)
    r.Update()
    img = r.GetOutput()
    sc = img.GetPointData().GetScalars()
    w, h, _ = img.GetDimensions()
    values = set()
    for i in range(0, sc.GetNumberOfTuples(), 97):
        values.add(tuple(int(c) for c in sc.GetTuple(i)[:3]))
    if w != 640 or h != 480 or len(values) < 10:
        fail("%s: %dx%d with %d distinct colours: a blank picture" % (png, w, h, len(values)))
    ok("picture %s: %dx%d, %d bytes, %d distinct colours in a sample; coloured by %s"
       % (png, w, h, os.path.getsize(png), len(values), colour[-1]))


if __name__ == "__main__":
    main(sys.argv)
