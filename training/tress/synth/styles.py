"""Style specifications: every groom parameter as a (lo, hi) range that the seed draws from.

A StyleSpec is a frozen dataclass of ranges (metres, radians or plain numbers as each field
says), with optional feature blocks (Curl, Wave, Cut, Fringe, Tie) that are None where a style
has none. `draw(rng)` samples one value per range, uniformly, in field order, and returns the
same structure with floats: the sampled hairstyle's parameters. `describe()` is the JSON form
`tress synth --list-styles` prints.
"""
from __future__ import annotations

import dataclasses
import functools
from dataclasses import dataclass, fields

import numpy as np

Range = tuple[float, float]


class Ranges:
    """Mixin for frozen dataclasses whose tuple fields are (lo, hi) ranges."""

    def draw(self, rng: np.random.Generator):
        """A frozen dataclass of the same field names: each range drawn uniformly, in field
        order; feature blocks drawn recursively; other fields copied."""
        values = {}
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, tuple):
                values[f.name] = float(rng.uniform(*value))
            elif isinstance(value, Ranges):
                values[f.name] = value.draw(rng)
            else:
                values[f.name] = value
        return _drawn_type(type(self))(**values)

    def describe(self) -> dict:
        """JSON-ready {field: [lo, hi] | nested block | value}."""
        out = {}
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, tuple):
                out[f.name] = [float(value[0]), float(value[1])]
            elif isinstance(value, Ranges):
                out[f.name] = value.describe()
            else:
                out[f.name] = value
        return out

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, tuple) and not (len(value) == 2 and value[0] <= value[1]):
                raise ValueError(f"{type(self).__name__}.{f.name}: expected (lo, hi) with "
                                 f"lo <= hi, got {value}")


@functools.cache
def _drawn_type(cls: type) -> type:
    """The frozen dataclass holding one draw of `cls`: same field names, drawn values."""
    return dataclasses.make_dataclass(f"{cls.__name__}Draw", [f.name for f in fields(cls)],
                                      frozen=True)


# ---------------------------------------------------------------------------------- features
@dataclass(frozen=True)
class Curl(Ranges):
    """Helical curls around the strand's path (Blender's Curl node).

    radius: metres (the clump's coil radius). tightness: sine of the helix angle, the share of
    the arc spent going round (0 straight, 1 a flat coil); with the strand's length it sets the
    turns, turns = length tightness / (2 pi radius), clamped to CURL_TURNS; the radius yields to
    the clamp. start: metres of arc from the root before the curl reaches full radius.
    """

    radius: Range
    tightness: Range
    start: Range


# Turns a curl may make along one strand: 4.5+ to read as a curl and to sit in the DCT band
# 8..40 (a curl of T turns peaks near coefficient 2T), 17 at most so 100 points give 5.8+ a turn.
CURL_TURNS = (4.5, 17.0)


@dataclass(frozen=True)
class Wave(Ranges):
    """Planar waves, side to side in the hair's sheet (Blender's Curl node with a flat profile).

    amplitude, wavelength: metres. start: metres of arc before the wave reaches full amplitude.
    """

    amplitude: Range
    wavelength: Range
    start: Range


@dataclass(frozen=True)
class Cut(Ranges):
    """A clean cut at a height: strands end where they first drop below it (a bob).

    y: metres, the cut height at the back-to-front middle of the head; slope: how much lower the
    cut is per metre toward the face (positive: an A-line, longer in front); tuck: metres the
    ends turn in toward the neck over their last TUCK_LENGTH.
    """

    y: Range
    slope: Range
    tuck: Range


@dataclass(frozen=True)
class Fringe(Ranges):
    """Bangs: the scalp in front of `depth` metres behind the front hairline and within
    `width` / 2 of the middle is combed forward over the forehead and cut at height y (brows)."""

    depth: Range
    width: Range
    y: Range


@dataclass(frozen=True)
class Tie(Ranges):
    """A ponytail: every strand runs over the scalp to a tie at height y (metres) on the back of
    the head, standing `lift` metres off the skin, and falls from there as one bundle of
    `radius` metres, spreading by `flare` metres per metre of tail."""

    y: Range
    lift: Range
    radius: Range
    flare: Range


# ---------------------------------------------------------------------------------- the spec
@dataclass(frozen=True)
class StyleSpec(Ranges):
    """One hairstyle family: a range per groom parameter, plus optional feature blocks.

    Lengths are metres of arc along the strand (what Hairstyle.lengths measures, curls
    included), angles radians, weights plain numbers against the combing direction's 1.
    """

    description: str  # one line for `tress synth --list-styles`
    # Growth of the guides (growth.py).
    length: Range  # strand length before its tip is evened (see length_jitter), metres
    length_jitter: Range  # each strand loses up to this fraction of its length (uneven tips)
    part_x: Range  # parting offset from the middle of the head, metres
    part_back: Range  # metres behind the front hairline the parting runs (0: a crown whorl)
    comb_back: Range  # backward bias of the combing (negative: brushed forward)
    radial: Range  # weight of pointing straight out of the head (an afro is picked out)
    flat: Range  # how far the combing lies along the skin, not out of it (0..1)
    lift: Range  # root angle above the skin, radians
    stiffness: Range  # metres of arc a strand takes to turn to its target (more: volume)
    gravity: Range  # weight of straight down on the head, against the combing (0..1)
    hang: Range  # how far gravity takes over off the skin (1: hangs plumb; coils spring)
    volume: Range  # metres of clearance the hair builds over the skin (its layers)
    noise: Range  # amplitude of smooth random swerves of the guides' direction
    # Detail of the dense strands (detail.py).
    clumps: Range  # clumps at 10,000 strands (scaled with the strand count)
    clump: Range  # how far tips pull to their clump's centre strand (0..1)
    clump_shape: Range  # exponent of that pull along the strand (large: only the tips)
    frizz: Range  # metres a tip strays in its own random direction
    either_side: bool = False  # a side parting: its side (the sign of part_x) is drawn too
    curl: Curl | None = None
    wave: Wave | None = None
    cut: Cut | None = None
    fringe: Fringe | None = None
    tie: Tie | None = None


def _deg(lo: float, hi: float) -> Range:
    return (float(np.radians(lo)), float(np.radians(hi)))


# ---------------------------------------------------------------------------------- catalogue
# Shared settings first; each style states only what sets it apart. Reasons are in comments.
_STRAIGHT = dict(
    length_jitter=(0.05, 0.15),  # a few centimetres of uneven tips
    part_x=(-0.008, 0.008),  # a centre parting, never ruler-straight on the midline
    part_back=(0.06, 0.10),  # the parting runs from the hairline most of the way to the crown
    comb_back=(0.2, 0.5),  # combed a little backward: the front falls beside the face
    radial=(0.0, 0.0),  # combed, not picked out
    flat=(1.0, 1.0),  # combed flat along the skin
    lift=_deg(5, 20),  # long hair leaves the skin at a shallow angle
    stiffness=(0.03, 0.06),  # turns to gravity within a few centimetres: lies on the head
    gravity=(0.55, 0.75),  # on the head, combing still has a say
    hang=(1.0, 1.0),  # off the head it hangs plumb
    volume=(0.006, 0.014),  # a centimetre of hair built up over the skin
    noise=(0.05, 0.15),  # gentle swerves: combed, not plastic
    clumps=(100.0, 250.0),  # loose locks
    clump=(0.15, 0.35),  # tips gather a little
    clump_shape=(1.5, 3.0),  # ... mostly near the ends
    frizz=(0.001, 0.004),  # a few stray tips
)

STYLES: dict[str, StyleSpec] = {
    "buzz": StyleSpec(
        description="buzz cut: 0.5-2 cm hair standing off the scalp",
        length=(0.005, 0.02),  # clipper lengths
        length_jitter=(0.1, 0.3),  # clipped hair is visibly uneven at this scale
        part_x=(-0.01, 0.01), part_back=(0.0, 0.0),  # no parting: grows from the crown whorl
        comb_back=(-0.3, 0.5),  # the grain runs forward or back
        radial=(0.0, 0.0),  # the lift stands it up; the grain gives it a direction
        flat=(0.0, 0.3),  # clipped hair points out of the skin
        lift=_deg(35, 60),  # short hair stands up off the skin
        stiffness=(0.05, 0.1),  # stiffer than its length: it does not bend
        gravity=(0.0, 0.15),  # too short to droop
        hang=(0.0, 0.0),
        volume=(0.0, 0.002),
        noise=(0.0, 0.1),
        clumps=(200.0, 400.0), clump=(0.0, 0.1), clump_shape=(1.0, 2.0),
        frizz=(0.0005, 0.0015),
    ),
    "short": StyleSpec(
        description="short crop: 3-10 cm, combed from the crown, forward or back",
        length=(0.03, 0.10),
        length_jitter=(0.1, 0.3),  # layered ends
        part_x=(-0.03, 0.03), part_back=(0.0, 0.0),  # whorl somewhere near the crown
        comb_back=(-0.6, 0.6),  # brushed forward (negative) or back
        radial=(0.0, 0.0),
        flat=(0.7, 1.0),
        lift=_deg(5, 15),  # lifts at the root, then lies combed
        stiffness=(0.01, 0.025),  # follows the combing around the skull
        gravity=(0.3, 0.5),  # droops at the tips
        hang=(0.5, 0.8),  # short hair is springy
        volume=(0.003, 0.006),
        noise=(0.05, 0.15),
        clumps=(150.0, 300.0), clump=(0.05, 0.2), clump_shape=(1.0, 2.0),
        frizz=(0.0005, 0.002),
    ),
    "medium_straight": StyleSpec(
        description="straight, 15-30 cm, centre parting, to the chin or shoulders",
        length=(0.15, 0.30), **_STRAIGHT),
    "long_straight": StyleSpec(
        description="straight, 35-60 cm, centre parting, down the back",
        length=(0.35, 0.60), **_STRAIGHT),
    "bob": StyleSpec(
        description="bob: cut in a clean line at the jaw, level or longer in front",
        length=(0.32, 0.40),  # grown long enough to reach the cut everywhere, then cut
        **{**_STRAIGHT,
           "length_jitter": (0.0, 0.0),  # a clean line: the dense strands are cut too
           "volume": (0.005, 0.010),  # close to the head, rounded by the layers
           "stiffness": (0.04, 0.06),
           "clump": (0.05, 0.15),
           "frizz": (0.0, 0.001)},
        cut=Cut(y=(1.63, 1.665),  # the jaw line (the chin is at 1.625)
                slope=(0.0, 0.3),  # up to 3 cm longer in front per 10 cm: an A-line
                tuck=(0.005, 0.015)),  # the ends turn under a little
    ),
    "side_part": StyleSpec(
        description="side parting, 15-35 cm: the larger side sweeps over the top",
        length=(0.15, 0.35),
        **{**_STRAIGHT, "part_x": (0.03, 0.05)},  # 3-5 cm off the middle
        either_side=True,
    ),
    "bangs": StyleSpec(
        description="bangs: a fringe combed over the forehead, cut at the brows",
        length=(0.15, 0.35), **_STRAIGHT,
        fringe=Fringe(depth=(0.04, 0.07),  # metres of scalp behind the hairline
                      width=(0.10, 0.14),  # temple to temple
                      y=(1.74, 1.76)),  # the brows are at 1.74
    ),
    "ponytail": StyleSpec(
        description="ponytail: pulled over the scalp to a tie at the back, falling from there",
        length=(0.35, 0.55),
        **{**_STRAIGHT,
           "part_back": (0.0, 0.0),  # slicked back, no parting
           "lift": _deg(0, 5),  # pulled flat
           "stiffness": (0.02, 0.04),
           "gravity": (0.0, 0.1),  # tension, not gravity, holds it until the tie
           "hang": (0.0, 0.0),
           "volume": (0.002, 0.005),  # taut on the scalp
           "clump": (0.1, 0.25)},
        tie=Tie(y=(1.72, 1.80),  # low (nape) to high (crown) ponytail
                lift=(0.010, 0.015),  # the band's thickness off the skin
                radius=(0.008, 0.012),  # a thick bundle at the band
                flare=(0.05, 0.15)),  # spreads a few centimetres toward the tips
    ),
    "wavy": StyleSpec(
        description="wavy: planar S-waves along 25-50 cm strands",
        length=(0.25, 0.50), **_STRAIGHT,
        wave=Wave(amplitude=(0.006, 0.012),  # a gentle S, not a zig-zag
                  wavelength=(0.06, 0.10),  # 2.5-8 waves
                  start=(0.03, 0.06)),  # straight at the root
    ),
    "curly": StyleSpec(
        description="curly: helical curls of 6-14 mm radius (ringlets)",
        length=(0.30, 0.55),
        **{**_STRAIGHT,
           "lift": _deg(20, 40),
           "stiffness": (0.05, 0.08),  # curls hold volume
           "gravity": (0.4, 0.6),
           "hang": (0.6, 0.9),  # curls spring a little
           "volume": (0.015, 0.025),  # over the curls' own radius
           "clump": (0.3, 0.5),  # ringlets
           "clump_shape": (0.7, 1.5),
           "frizz": (0.003, 0.008)},
        curl=Curl(radius=(0.006, 0.014), tightness=(0.65, 0.80), start=(0.01, 0.03)),
    ),
    "coily": StyleSpec(
        description="coily afro: tight 2-4.5 mm coils standing out from the head",
        length=(0.18, 0.35),  # 8+ turns: most of the arc goes round
        **{**_STRAIGHT,
           "part_back": (0.0, 0.0),  # no parting
           "radial": (0.7, 1.0),  # picked out, away from the head
           "flat": (0.0, 0.0),
           "lift": _deg(60, 85),  # grows out from the scalp
           "stiffness": (0.10, 0.20),  # coils hold their shape: a rounded silhouette
           "gravity": (0.05, 0.15),
           "hang": (0.0, 0.2),  # picked out: the coils hold the shape
           "volume": (0.02, 0.04),
           "clumps": (300.0, 600.0), "clump": (0.3, 0.6), "clump_shape": (0.7, 1.5),
           "frizz": (0.005, 0.012)},
        curl=Curl(radius=(0.002, 0.0045), tightness=(0.88, 0.95), start=(0.005, 0.01)),
    ),
}
