"""The typed manifest: the shipped one reads and writes back byte for byte; a broken one is refused."""
import json

import pytest

from tress.runtime.manifest import MANIFEST, Manifest, PackageError
from tress.runtime.package import default_models_dir


def _shipped_text() -> str:
    return (default_models_dir() / MANIFEST).read_text()


def test_shipped_manifest_writes_back_byte_for_byte():
    text = _shipped_text()
    manifest = Manifest.from_json(json.loads(text))
    assert manifest.to_text() == text
    assert manifest.model.curl_code == manifest.document["model"]["curl_code"]
    assert manifest.head_grid.rounds == manifest.document["head_grid"]["rounds"]
    assert manifest.head_grid.face.spec() == manifest.document["head_grid"]["face"]
    assert {"guide_field", "guide_curves", "densify", "curl_field", "curl_curves"} <= set(manifest.graphs)


def test_incomplete_or_other_manifests_are_package_errors():
    document = json.loads(_shipped_text())
    del document["model"]["latent"]
    with pytest.raises(PackageError, match="not a complete version 5 manifest.*latent"):
        Manifest.from_json(document)
    with pytest.raises(PackageError, match="manifest version 4"):
        Manifest.from_json({**document, "version": 4})
    with pytest.raises(PackageError, match="not a Tress model manifest"):
        Manifest.from_json([])
