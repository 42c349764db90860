"""Hairstyle files: read and write by extension.

    hairstyle = formats.read("Bangs_100.hair")
    formats.write("bangs.ply", hairstyle, ascii=True)

Readers keep a file's own units and frame. Malformed input raises FormatError naming the file,
the byte offset (binary) or line (text) and the reason; declared counts are checked against the
file size before anything is allocated. Writes go to a temporary file beside the target, then
os.replace, so a failed write never leaves a half-written file. docs/formats.md describes each
format.

Every format module has read(data: bytes, path, **options) -> Hairstyle and/or
write(f: BinaryIO, hairstyle, path, **options); `path` only names the file in errors. USD is
read by usd-core, which opens the file itself (read_path), and Alembic is written by Blender's
bpy in another process (tress.formats.alembic), which writes a file itself (write_path).
"""
from __future__ import annotations

from pathlib import Path

from tress.atomic import atomic_path
from tress.core.hairstyle import Hairstyle
from tress.formats import alembic, ct2hair, cyhair, npz, obj, ply, tressfx, usc, usd, usda
from tress.formats.errors import FormatError

_READERS = {
    ".data": usc.read,
    ".hair": cyhair.read,
    ".obj": obj.read,
    ".ply": ply.read,
    ".bin": ct2hair.read,
    ".tfx": tressfx.read,
    ".npz": npz.read,
}
_PATH_READERS = {".usda": usd.read_path, ".usdc": usd.read_path, ".usdz": usd.read_path}
_WRITERS = {
    ".data": usc.write,
    ".hair": cyhair.write,
    ".obj": obj.write,
    ".ply": ply.write,
    ".usda": usda.write,
    ".npz": npz.write,
}
_PATH_WRITERS = {".abc": alembic.write_path}
READ_FORMATS = (*_READERS, *_PATH_READERS)
WRITE_FORMATS = (*_WRITERS, *_PATH_WRITERS)
# Where a generated hairstyle's guides go by default (tress generate; the page's GUIDE_FORMATS in
# web/src/io/formats.ts): the groom format whose tools tell guides from strands and read the
# closest guides. .npz keeps guide flags too but is Tress's own archive, left as it was.
GUIDE_FORMATS = (".usda",)

__all__ = ["FormatError", "GUIDE_FORMATS", "READ_FORMATS", "WRITE_FORMATS", "read", "write"]


def read(path, **options) -> Hairstyle:
    """The validated hairstyle in `path`, its reader chosen by extension.

    options go to the reader (only .ply takes one: points_per_strand). OSError (a missing file)
    passes through; everything wrong with the content is a FormatError.
    """
    suffix = Path(path).suffix.lower()
    if suffix in _PATH_READERS:
        return _PATH_READERS[suffix](path, **options)
    reader = _READERS.get(suffix)
    if reader is None:
        raise FormatError(path, None, f"cannot read {Path(path).suffix!r} files; readable: "
                          f"{', '.join(READ_FORMATS)}")
    return reader(Path(path).read_bytes(), path, **options)


def write(path, hairstyle: Hairstyle, **options) -> None:
    """Write a valid hairstyle to `path`, the writer chosen by extension.

    options go to the writer (.ply: ascii; .usda, .abc: default_width; .usda: closest, the
    dense strands' closest guides, tress.core.closest_guides). Raises HairstyleError for
    an invalid hairstyle, FormatError for one the format cannot hold.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in _WRITERS and suffix not in _PATH_WRITERS:
        raise FormatError(path, None, f"cannot write {path.suffix!r} files; writable: "
                          f"{', '.join(WRITE_FORMATS)}")
    hairstyle.validate()
    with atomic_path(path) as temp:
        if suffix in _PATH_WRITERS:
            _PATH_WRITERS[suffix](temp, hairstyle, path, **options)
        else:
            with open(temp, "wb") as f:
                _WRITERS[suffix](f, hairstyle, path, **options)
