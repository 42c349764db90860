"""The canonical head: geometry only, no hair.

sdf.py      Head, the procedural signed-distance head, its mesh and SKIN_CLEARANCE
scalp.py    ScalpMap, the scalp's area-preserving uv map, and the hairline
grid.py     HeadGrid: the sdf sampled on a grid (what grooming and keep-out query)
uvtable.py  the scalp map tabulated for the model package (the page's uv -> point lookup)
"""
