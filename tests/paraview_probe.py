"""Run by pvbatch from check_paraview_view.py: what ParaView's XDMF reader makes of a run.xmf,
as JSON: the time steps and, at each, every block's name, point and cell counts, cell types,
array names and bounds. Usage: pvbatch paraview_probe.py RUN.xmf OUT.json"""
import json
import sys

from paraview import servermanager
from paraview import simple as pv

xmf, out = sys.argv[1:3]
reader = pv.XDMFReader(FileNames=[xmf])
reader.UpdatePipelineInformation()
times = list(reader.TimestepValues or [])
steps = []
for t in times:
    reader.UpdatePipeline(t)
    data = servermanager.Fetch(reader)
    blocks = {}
    it = data.NewIterator()
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        b = it.GetCurrentDataObject()
        name = it.GetCurrentMetaData().Get(data.NAME())
        pd, cd = b.GetPointData(), b.GetCellData()
        blocks[name] = {
            "points": b.GetNumberOfPoints(),
            "cells": b.GetNumberOfCells(),
            "cell_types": sorted({b.GetCellType(i) for i in range(b.GetNumberOfCells())}),
            "point_arrays": sorted(pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())),
            "cell_arrays": sorted(cd.GetArrayName(i) for i in range(cd.GetNumberOfArrays())),
            "bounds": list(b.GetBounds()),
            "cell_ranges": {cd.GetArrayName(i): list(cd.GetArray(i).GetRange(-1)) for i in range(cd.GetNumberOfArrays())},
        }
        it.GoToNextItem()
    steps.append({"time": t, "blocks": blocks})
with open(out, "w") as f:
    json.dump({"times": times, "steps": steps}, f, indent=1)
