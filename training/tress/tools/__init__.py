"""Tools around the library: pictures, benchmarks and parametric test hair.

render.py           PNG renders of a hairstyle with the canonical head, and contact sheets
bench.py            `make bench`: speed and memory of the representation
parametric_hair.py  cheap seeded hairstyles for tests and benchmarks (not a groomer)
"""
