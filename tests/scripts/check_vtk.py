#!/usr/bin/python3
"""Reads a volume run's VTK output back with VTK's own readers (python3-vtk9) and checks it
against the run's time series: one snapshot per collection entry, the particle count at that time,
radius/velocity/id arrays, positions inside the periodic box. Usage: check_vtk.py RUN_DIR"""
import csv
import json
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

d = Path(sys.argv[1])
edge = json.loads((d / "run.json").read_text())["derived"]["box_edge_m"]
counts = {round(float(r["t"]), 9): int(r["n"]) for r in csv.DictReader(open(d / "timeseries.csv"))}
entries = ET.parse(d / "particles.pvd").getroot().find("Collection").findall("DataSet")
assert len(entries) >= 2, f"expected several snapshots, got {len(entries)}"
for e in entries:
    t = round(float(e.get("timestep")), 9)
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(str(d / e.get("file")))
    reader.Update()
    poly = reader.GetOutput()
    n = poly.GetNumberOfPoints()
    assert n == counts[t], f"t = {t}: {n} points, time series says {counts[t]}"
    assert poly.GetNumberOfVerts() == n
    pd = poly.GetPointData()
    radius = vtk_to_numpy(pd.GetArray("radius"))
    velocity = vtk_to_numpy(pd.GetArray("velocity"))
    ids = vtk_to_numpy(pd.GetArray("id"))
    assert radius.shape == (n,) and velocity.shape == (n, 3) and len(set(ids.tolist())) == n
    assert (radius > 1e-8).all() and (radius < 1e-4).all()
    x = vtk_to_numpy(poly.GetPoints().GetData())
    assert (x >= 0).all() and (x < edge).all(), "positions must be wrapped into the box"
print(f"{len(entries)} snapshots read back with vtkXMLPolyDataReader; counts match timeseries.csv")
