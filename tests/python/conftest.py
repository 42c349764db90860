from pathlib import Path

import pytest

from tress.samples import sample_hairstyle

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures"


@pytest.fixture(scope="session")
def straight():
    """(400, 100, 3) straight sample strands."""
    return sample_hairstyle(400, seed=1).dense()


@pytest.fixture(scope="session")
def curly():
    """(400, 100, 3) strands with 8 mm curls."""
    return sample_hairstyle(400, seed=2, curl_radius=0.008).dense()
