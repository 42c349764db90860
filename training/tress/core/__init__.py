"""The representation: strands, their spectral split, guides and distances (paper 2.1-2.3).

hairstyle.py       Hairstyle: ragged strands with optional root uv, guide flags and widths
resample.py        arc-length resampling of strands
curves.py          polyline helpers (unit vectors, arc lengths, cuts, transport frames)
spectral.py        the DCT low/high split and its exact inverse
guides.py          k-medoids optimal guides and the other guide methods
metrics.py         chamfer and strand distances, blocked to a memory budget
closest_guides.py  each strand's closest guides (the .usda writer's guide links)
"""
