"""Run by ParaView's pvbatch (under xvfb-run): opens a plate run's XDMF description with each of
ParaView's XDMF readers, writes what they read at every stored time as JSON, and renders the last
time to a PNG with the default reader.

    xvfb-run -a -s "-screen 0 1280x1024x24" pvbatch paraview_read_plate.py RUN.xdmf OUT.json OUT.png
"""
import json
import sys

import numpy as np
from paraview import servermanager
from paraview import simple
from vtk.util.numpy_support import vtk_to_numpy

xdmf, out_json, out_png = sys.argv[1:4]


def first_block(data):
    while data.IsA("vtkMultiBlockDataSet"):
        data = data.GetBlock(0)
    return data


readers = {
    "XDMFReader": lambda: simple.XDMFReader(FileNames=[xdmf]),
    "Xdmf3ReaderS": lambda: simple.Xdmf3ReaderS(FileName=[xdmf]),
    "Xdmf3ReaderT": lambda: simple.Xdmf3ReaderT(FileName=[xdmf]),
}
report = {}
for name, make in readers.items():
    reader = make()
    reader.UpdatePipelineInformation()
    times = [float(t) for t in reader.TimestepValues]
    frames = []
    for t in times:
        reader.UpdatePipeline(t)
        data = first_block(servermanager.Fetch(reader))
        array = data.GetPointData().GetArray("z")
        frames.append({
            "class": data.GetClassName(),
            "cells": data.GetNumberOfCells(),
            "points": vtk_to_numpy(data.GetPoints().GetData()).tolist(),
            "z": vtk_to_numpy(array).tolist() if array is not None else None,
        })
    report[name] = {"times": times, "frames": frames}
    simple.Delete(reader)
with open(out_json, "w") as handle:
    json.dump(report, handle)

# A picture of the last time as a reader of the paper would want it: the plate seen from above,
# coloured by z with its scale.
reader = simple.XDMFReader(FileNames=[xdmf])
reader.UpdatePipelineInformation()
last = reader.TimestepValues[-1]
view = simple.GetActiveViewOrCreate("RenderView")
view.ViewSize = [800, 500]
view.ViewTime = last
view.OrientationAxesVisibility = 0
view.Background = [1, 1, 1]
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass
display = simple.Show(reader, view)
simple.ColorBy(display, ("POINTS", "z"))
display.RescaleTransferFunctionToDataRange(False, True)
bar = simple.GetScalarBar(simple.GetColorTransferFunction("z"), view)
bar.Title = f"z at t = {last:g}"
bar.ComponentTitle = ""
bar.TitleColor = bar.LabelColor = [0, 0, 0]
display.SetScalarBarVisibility(view, True)
view.InteractionMode = "2D"
simple.ResetCamera(view)
simple.SaveScreenshot(out_png, view, ImageResolution=[800, 500])
