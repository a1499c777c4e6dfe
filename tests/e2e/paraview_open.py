"""Run by pvbatch: open OUT/results.xdmf as a ParaView user would, report what ParaView read, render a PNG.

Usage: pvbatch paraview_open.py results.xdmf out.png
Prints one line: aedem-xdmf particles=N bonds=B contacts=C damage_max=D timesteps=T
"""
import sys

from paraview import servermanager
from paraview.simple import (ColorBy, GetActiveViewOrCreate, Render, ResetCamera, SaveScreenshot, Show,
                             UpdatePipeline, XDMFReader)

xdmf, png = sys.argv[1], sys.argv[2]
reader = XDMFReader(FileNames=[xdmf])
times = list(reader.TimestepValues)
reader.UpdatePipeline(times[-1])
data = servermanager.Fetch(reader)  # a multiblock: particles, bonds, contacts
counts = {}
damage_max = None
for b in range(data.GetNumberOfBlocks()):
    name = data.GetMetaData(b).Get(data.NAME()).split("[")[0]  # the reader appends the time index
    block = data.GetBlock(b)
    counts[name] = block.GetNumberOfCells()
    if name == "particles":
        damage_max = block.GetPointData().GetArray("damage").GetRange()[1]
view = GetActiveViewOrCreate("RenderView")
view.ViewSize = [800, 600]
display = Show(reader, view)
ColorBy(display, ("POINTS", "damage"))
ResetCamera(view)
Render(view)
SaveScreenshot(png, view)
print(f"aedem-xdmf particles={counts.get('particles', 0)} bonds={counts.get('bonds', 0)} "
      f"contacts={counts.get('contacts', 0)} damage_max={damage_max!r} timesteps={len(times)}")
