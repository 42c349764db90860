"""`python -m tress.synth`: seconds to groom a 10,000-strand hairstyle of each style, as JSON
(best of 3; the head grid and scalp map are built first)."""
import json

from tress.synth import bench_styles

print(json.dumps({style: round(s, 3) for style, s in bench_styles(repeats=3).items()}, indent=2))
