"""Hair placed against the head: fitting a file onto the canonical head and keeping strands out.

align.py      `tress align`: a similarity fit of a hairstyle's roots onto the canonical scalp
conform.py    the smooth deformations that bring fitted roots onto the skin and hair out of it
relax.py      follow-the-leader and settling strands outside a HeadGrid (grooming's and keep-out's step)
shape.py      reports of how a hairstyle sits on the head (inside fraction, root offsets)
"""
