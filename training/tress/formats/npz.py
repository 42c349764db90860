"""Tress's own .npz hairstyles (np.savez), read and write.

Arrays: points (P, 3) float32, offsets (N + 1,) int64, and, when the hairstyle has them,
root_uv (N, 2) float32, guide (N,) bool, width (N,) float32; dropped () int64.
Read checks every entry before loading it: only those names, stored (uncompressed, as np.savez
writes) .npy entries whose declared shape fits the entry's size, no pickled objects
(allow_pickle=False); then the Hairstyle's shapes and values are validated. Errors give the
byte offset of the zip entry at fault.
"""
from __future__ import annotations

import io
import tokenize
import zipfile
from typing import BinaryIO

import numpy as np

from tress.core.hairstyle import Hairstyle
from tress.formats.assemble import format_errors
from tress.formats.errors import FormatError

_KINDS = {"points": "f", "offsets": "iu", "root_uv": "f", "guide": "b", "width": "f",
          "dropped": "iu"}
_EXTRAS = ("root_uv", "guide", "width")
# What zipfile raises on a corrupt archive; NotImplementedError: a claimed newer zip version.
_ZIP_ERRORS = (zipfile.BadZipFile, EOFError, OSError, ValueError, NotImplementedError)


def read(data: bytes, path) -> Hairstyle:
    if not data.startswith(b"PK\x03\x04"):
        raise FormatError(path, 0, "not an .npz file (no zip signature)")
    try:
        archive = zipfile.ZipFile(io.BytesIO(data))
        infos = archive.infolist()
    except _ZIP_ERRORS as error:
        raise FormatError(path, 0, f"unreadable zip archive: {error}") from None
    arrays = {}
    for info in infos:
        arrays[info.filename.removesuffix(".npy")] = _read_entry(archive, info, path)
    for name in ("points", "offsets"):
        if name not in arrays:
            raise FormatError(path, None, f"no {name!r} array (has {sorted(arrays)})")
    dropped = arrays.pop("dropped", np.zeros((), np.int64))
    if dropped.shape != () or dropped < 0:
        raise FormatError(path, None, f"dropped must be a count >= 0, got {dropped!r}")
    with format_errors(path):
        return Hairstyle(arrays["points"], arrays["offsets"], dropped=int(dropped),
                         **{k: arrays.get(k) for k in _EXTRAS}).validate()


def _read_entry(archive: zipfile.ZipFile, info: zipfile.ZipInfo, path) -> np.ndarray:
    name, at = info.filename.removesuffix(".npy"), info.header_offset
    if name not in _KINDS or not info.filename.endswith(".npy"):
        raise FormatError(path, at, f"unexpected entry {info.filename!r}; a Tress .npz holds "
                          f"{', '.join(k + '.npy' for k in _KINDS)}")
    if info.compress_type != zipfile.ZIP_STORED or info.flag_bits & 0x1:
        raise FormatError(path, at, f"entry {info.filename!r} is compressed or encrypted; "
                          "Tress writes np.savez (stored) archives")
    try:
        with archive.open(info) as f:  # peek at the .npy header before numpy reads the data
            version = np.lib.format.read_magic(f)
            read_header = (np.lib.format.read_array_header_1_0 if version == (1, 0)
                           else np.lib.format.read_array_header_2_0)
            shape, _, dtype = read_header(f)
        problem = _problem(name, shape, dtype, info.file_size)
        if problem is None:
            with archive.open(info) as f:
                return np.lib.format.read_array(f, allow_pickle=False)
    # numpy's .npy header parser lets tokenize.TokenError escape for some broken headers.
    except (*_ZIP_ERRORS, tokenize.TokenError) as error:
        raise FormatError(path, at, f"entry {info.filename!r}: {error}") from None
    raise FormatError(path, at, problem)


def _problem(name: str, shape: tuple, dtype: np.dtype, entry_size: int) -> str | None:
    """Why an entry's .npy header is unacceptable, checked before its data is read."""
    if dtype.hasobject or dtype.kind not in _KINDS[name]:
        return f"{name} has dtype {dtype}"
    size = int(np.prod(shape, dtype=object)) * dtype.itemsize  # Python ints: no overflow
    if size > entry_size:
        return f"{name} declares shape {shape} of {size} bytes but its entry holds {entry_size}"
    return None


def write(f: BinaryIO, hairstyle: Hairstyle, path) -> None:
    extras = {k: getattr(hairstyle, k) for k in _EXTRAS if getattr(hairstyle, k) is not None}
    np.savez(f, points=hairstyle.points, offsets=hairstyle.offsets,
             dropped=np.int64(hairstyle.dropped), **extras)
