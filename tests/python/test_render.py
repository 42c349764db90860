import numpy as np
import pytest
from matplotlib.image import imread

from tress.core.hairstyle import Hairstyle
from tress.tools.parametric_hair import sample_hairstyle
from tress.tools.render import BACKGROUND, GUIDE, contact_sheet, render_hairstyle, render_view
from tress.tools.shading import root_colours


def _line(a, b, n=20):
    """(n, 3) points from a to b."""
    t = np.linspace(0.0, 1.0, n)[:, None]
    return (1 - t) * np.asarray(a, float) + t * np.asarray(b, float)


# Inside the head's outline seen from the front, so adding it never changes the framing.
BEHIND = _line((-0.03, 1.75, -0.20), (0.03, 1.75, -0.20))
IN_FRONT = _line((-0.03, 1.75, 0.20), (0.03, 1.75, 0.20))
CHIN = _line((-0.02, 1.62, 0.12), (0.02, 1.62, 0.12))  # a strand that is always there


def _differs(image):
    """(H, W) bool: pixels visibly different from the background."""
    return np.abs(image[..., :3] - BACKGROUND).max(axis=-1) > 0.05


def test_png_has_the_expected_size(tmp_path):
    out = tmp_path / "hair.png"
    render_hairstyle(sample_hairstyle(200, seed=1), out, size=96, title="small")
    image = imread(out)
    assert image.shape[:2] == (96, 2 * 96)
    assert not list(tmp_path.glob("*.tmp"))  # written through a temp file, then replaced


def test_hair_pixels_differ_from_background_where_strands_are():
    # A vertical strand down the middle and one short strand to frame against, no head.
    hair = Hairstyle.from_strands([_line((0, 1.6, 0), (0, 1.9, 0)), _line((0.1, 1.6, 0),
                                                                          (0.1, 1.62, 0))])
    image = render_view(hair, "front", size=80, head=False)
    drawn = _differs(image)
    assert image.shape == (80, 80, 3)
    # The long strand is a thin unbroken line down the image, left of centre (the view is
    # centred on both strands); the short one sits low on the right; the borders stay blank.
    columns = np.flatnonzero(drawn[10:60].any(axis=0))
    assert len(columns) <= 3 and columns.max() < 40
    assert drawn[10:60, columns].any(axis=1).all()
    assert drawn[60:, 40:].any() and not drawn[:60, 40:].any()
    assert not drawn[:2].any() and not drawn[:, -2:].any()


def test_the_head_hides_hair_behind_it_and_not_hair_in_front():
    base = render_view(Hairstyle.from_strands([CHIN]), "front", size=96)
    behind = render_view(Hairstyle.from_strands([CHIN, BEHIND]), "front", size=96)
    in_front = render_view(Hairstyle.from_strands([CHIN, IN_FRONT]), "front", size=96)
    assert np.abs(behind - base).max() < 1 / 255
    assert (np.abs(in_front - base).max(axis=-1) > 0.1).sum() >= 10
    # From the back the same strand is in front of the head.
    back = render_view(Hairstyle.from_strands([CHIN, BEHIND]), "back", size=96)
    back_base = render_view(Hairstyle.from_strands([CHIN]), "back", size=96)
    assert (np.abs(back - back_base).max(axis=-1) > 0.1).sum() >= 10


def test_root_colour_separates_distant_roots():
    left = _line((-0.09, 1.78, 0.0), (-0.10, 1.60, 0.0))
    right = _line((0.09, 1.78, 0.0), (0.10, 1.60, 0.0))
    hair = Hairstyle.from_strands([left, right])
    for color, apart in [("root", True), ("tangent", False)]:
        image = render_view(hair, "front", size=96, color=color, head=False)
        drawn = _differs(image)
        half = drawn.shape[1] // 2
        mean = [image[:, sl][drawn[:, sl]].mean(axis=0) for sl in (np.s_[:half], np.s_[half:])]
        assert (np.abs(mean[0] - mean[1]).max() > 0.15) == apart
    colours = root_colours(np.array([[-0.09, 1.78, 0.0], [0.09, 1.78, 0.0]]))
    assert np.abs(colours[0] - colours[1]).max() > 0.3


def test_guides_are_drawn_in_their_own_colour():
    hair = sample_hairstyle(300, seed=4, length=0.1)
    plain = render_view(hair, "back", size=96)
    guided = render_view(hair, "back", size=96, guides=np.arange(0, 300, 30))
    near_guide = lambda im: (np.abs(im - GUIDE["tangent"]).max(axis=-1) < 0.25).sum()  # noqa: E731
    assert near_guide(guided) > 20 and near_guide(plain) == 0


def test_same_input_gives_the_same_bytes(tmp_path):
    hair = sample_hairstyle(300, seed=3, curl_radius=0.005)
    for name in ("a.png", "b.png"):
        render_hairstyle(hair, tmp_path / name, views=("front", "back"), size=64,
                         max_strands=120, guides=[1, 5])
    assert (tmp_path / "a.png").read_bytes() == (tmp_path / "b.png").read_bytes()


@pytest.mark.parametrize("kwargs, message", [
    ({"views": ("top",)}, "Unknown view 'top'"),
    ({"views": ()}, "at least one view"),
    ({"views": "front"}, "sequence of view names"),
    ({"color": "rainbow"}, "Unknown color 'rainbow'"),
    ({"size": 8}, "at least 32 pixels"),
    ({"guides": [400]}, r"Guide indices must lie in \[0, 10\)"),
])
def test_bad_options_raise_value_error(tmp_path, kwargs, message):
    with pytest.raises(ValueError, match=message):
        render_hairstyle(sample_hairstyle(10, seed=0), tmp_path / "x.png", **kwargs)
    assert not list(tmp_path.iterdir())


def test_bad_hairstyles_raise_value_error(tmp_path):
    empty = Hairstyle(np.zeros((0, 3)), np.zeros(1))
    with pytest.raises(ValueError, match="no strands"):
        render_hairstyle(empty, tmp_path / "x.png")
    nan = Hairstyle.from_strands([_line((0, 1.7, 0), (np.nan, 1.6, 0))])
    with pytest.raises(ValueError, match="non-finite"):
        render_hairstyle(nan, tmp_path / "x.png")
    with pytest.raises(ValueError, match="at least one"):
        contact_sheet([], tmp_path / "x.png")


def test_contact_sheet_grid(tmp_path):
    items = [(f"hair {i}", sample_hairstyle(50, seed=i)) for i in range(5)]
    contact_sheet(items, tmp_path / "sheet.png", columns=2, cell=64)
    assert imread(tmp_path / "sheet.png").shape[:2] == (3 * 64, 2 * 64)
    contact_sheet(items[:2], tmp_path / "wide.png", columns=4, cell=64)  # fewer items than columns
    assert imread(tmp_path / "wide.png").shape[:2] == (64, 2 * 64)
