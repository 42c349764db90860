// The TypeScript hairstyle readers and writers against Python's tress.formats: the reference
// files Python writes (tests/vectors/files, from sample.json's strands), the hairutil fixtures,
// and malformed input, whose error messages must read exactly as Python's (tests/vectors/errors.json
// and digests of Python's messages).
import { createHash } from 'node:crypto';
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { FormatError } from '../../web/src/io/errors';
import { READ_FORMATS, WRITE_FORMATS, readHairstyle, writeHairstyle } from '../../web/src/io/formats';
import { DEFAULT_WIDTH, type Hairstyle, HairstyleError, fromDense, pointCount, strandCount, validate, withGuides } from '../../web/src/io/hairstyle';
import { formatG } from '../../web/src/io/printf';
import { pyBytesRepr, pyFloat, pyFloatRepr, pySplit, pyStrRepr } from '../../web/src/io/pytext';
import { ROOT, decode, readVectors, type Encoded } from './vectors';

interface Sample {
  points: Encoded;
  offsets: number[];
  root_uv: Encoded;
  guide: boolean[];
  width: Encoded;
  formats: string[];
}

const doc = readVectors<Sample>('files/sample.json');
const sample: Hairstyle = {
  points: decode(doc.points) as Float32Array,
  offsets: Uint32Array.from(doc.offsets),
  rootUv: decode(doc.root_uv) as Float32Array,
  guide: Uint8Array.from(doc.guide, Number),
  width: decode(doc.width) as Float32Array,
  dropped: 0,
};
const reference = (ext: string): Uint8Array => new Uint8Array(readFileSync(`${ROOT}tests/vectors/files/sample${ext}`));
const fixture = (name: string): Uint8Array => new Uint8Array(readFileSync(`${ROOT}tests/fixtures/hairutil/${name}`));
const text = (bytes: Uint8Array): string => new TextDecoder().decode(bytes);
const ascii = (s: string): Uint8Array => new TextEncoder().encode(s);

function concat(...parts: Uint8Array[]): Uint8Array {
  const out = new Uint8Array(parts.reduce((n, p) => n + p.length, 0));
  let at = 0;
  for (const p of parts) { out.set(p, at); at += p.length; }
  return out;
}

/** Little-endian bytes of [type, value] words: 'i' int32, 'I' uint32, 'H' uint16, 'f' float32. */
function pack(...words: ['i' | 'I' | 'H' | 'f', number][]): Uint8Array {
  const size = { i: 4, I: 4, H: 2, f: 4 };
  const out = new Uint8Array(words.reduce((n, [t]) => n + size[t], 0));
  const view = new DataView(out.buffer);
  let at = 0;
  for (const [t, v] of words) {
    if (t === 'i') view.setInt32(at, v, true);
    else if (t === 'I') view.setUint32(at, v, true);
    else if (t === 'H') view.setUint16(at, v, true);
    else view.setFloat32(at, v, true);
    at += size[t];
  }
  return out;
}

const floats = (values: ArrayLike<number>): Uint8Array => pack(...Array.from(values, (v): ['f', number] => ['f', v]));

/** A .hair header (struct "<4sIIIIff3f88s"), info empty. */
function hairHeader(n: number, p: number, flags: number, segments: number, thickness: number): Uint8Array {
  return concat(ascii('HAIR'), pack(['I', n], ['I', p], ['I', flags], ['I', segments], ['f', thickness],
    ['f', 0], ['f', 1], ['f', 1], ['f', 1]), new Uint8Array(88));
}

/** A .tfx header (struct "<f7I32I"): version, strands, vertices per strand, positions offset. */
function tfxHeader(version: number, n: number, k: number, at: number): Uint8Array {
  return concat(pack(['f', version], ['I', n], ['I', k], ['I', at]), new Uint8Array(4 * 36));
}

/** USC-HairSalon .data bytes of strands given as lists of points. */
function dataFile(strands: number[][][]): Uint8Array {
  return concat(pack(['i', strands.length]), ...strands.map((s) => concat(pack(['i', s.length]), floats(s.flat()))));
}

const eye = [[1, 0, 0], [0, 1, 0], [0, 0, 1]];

/** The FormatError reading `bytes` as `name` throws. */
function readError(name: string, bytes: Uint8Array, pointsPerStrand?: number): FormatError {
  try {
    readHairstyle(name, bytes, { pointsPerStrand });
  } catch (error) {
    if (error instanceof FormatError) return error;
    throw error;
  }
  throw new Error(`${name} read without error`);
}

/** What reading gives: 'ok' for a valid hairstyle, else the FormatError; anything else throws. */
function outcome(name: string, bytes: Uint8Array): 'ok' | FormatError {
  try {
    validate(readHairstyle(name, bytes));
    return 'ok';
  } catch (error) {
    if (error instanceof FormatError) return error;
    throw error;
  }
}

function expectSameStrands(got: Hairstyle, want: Hairstyle): void {
  expect(Array.from(got.offsets)).toEqual(Array.from(want.offsets));
  expect(got.points).toEqual(want.points);
}

describe('printf %g', () => {
  it('writes what Python writes, ties rounded to even', () => {
    // ("%.9g" % v) in Python 3.11 for each v.
    const cases: [number, string][] = [
      [1234567.125, '1234567.12'], [1234567.375, '1234567.38'], [0.125, '0.125'], [2.5, '2.5'],
      [123456789, '123456789'], [1234567890, '1.23456789e+09'], [999999999.5, '1e+09'],
      [1e-4, '0.0001'], [1e-5, '1e-05'], [9.9999999e-5, '9.9999999e-05'], [0, '0'], [-0, '-0'],
      [5e-324, '4.94065646e-324'], [1.401298464324817e-45, '1.40129846e-45'],
      [3.4028234663852886e38, '3.40282347e+38'], [16777217, '16777217'], [-0.0583450682, '-0.0583450682'],
      [Math.fround(1e-4), '9.99999975e-05'], [Math.fround(0.1), '0.100000001'], [1e16, '1e+16'],
      [NaN, 'nan'], [Infinity, 'inf'], [-Infinity, '-inf'],
    ];
    for (const [v, want] of cases) expect(formatG(v, 9), String(v)).toBe(want);
    expect(formatG(0.125, 2)).toBe('0.12'); // a tie: C and Python round half to even
    expect(formatG(0.375, 2)).toBe('0.38');
    expect(formatG(9.5, 1)).toBe('1e+01');
    expect(formatG(1 / 3, 17)).toBe('0.33333333333333331');
  });

  it('%.9g reads back as the same float32 for any float32', () => {
    const word = new Uint32Array(1);
    const value = new Float32Array(word.buffer);
    let state = 12345;
    for (let i = 0; i < 20000; i++) {
      state = (Math.imul(state, 1664525) + 1013904223) >>> 0;
      word[0] = state;
      if (!Number.isFinite(value[0])) continue;
      expect(Math.fround(Number(formatG(value[0], 9)))).toBe(value[0]);
    }
  });
});

describe('Python text rules', () => {
  it('repr of floats, bytes and strings', () => {
    expect([1e39, 1e16, 123.0, 1e-5, 0.0001, 216095916032, 1.1, -0, NaN].map(pyFloatRepr))
      .toEqual(['1e+39', '1e+16', '123.0', '1e-05', '0.0001', '216095916032.0', '1.1', '-0.0', 'nan']);
    expect(pyBytesRepr(Uint8Array.from([0, 1, 97, 0x7f, 0x80, 0xff, 0x27, 0x22, 0x5c])))
      .toBe(String.raw`b'\x00\x01a\x7f\x80\xff\'"\\'`);
    expect(pyBytesRepr(ascii("a'b"))).toBe(`b"a'b"`);
    expect(pyStrRepr('a\tb\x85\xa0\u200b\u2028\ufffdé')).toBe(String.raw`'a\tb\x85\xa0\u200b\u2028` + "\ufffdé'");
  });

  it('float() and split() accept what Python accepts', () => {
    expect(['1_0', '+.5', '1.', '-inf', 'Infinity', 'nAn', '1e1_0'].map(pyFloat))
      .toEqual([10, 0.5, 1, -Infinity, Infinity, NaN, 1e10]);
    expect(['0x10', '', '1__0', '_1', '1_', 'infinit', '1e'].map(pyFloat)).toEqual(Array(7).fill(null));
    expect(pySplit(' v\x1c1\x852\u30003\ufeff ')).toEqual(['v', '1', '2', '3\ufeff']);
  });
});

describe('Hairstyle', () => {
  it('fromDense, counts and validate', () => {
    const h = fromDense(2, 3, Float32Array.from([0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0, 0, 2, 0, 0, 3, 0]));
    expect([strandCount(h), pointCount(h), Array.from(h.offsets)]).toEqual([2, 6, [0, 3, 6]]);
    expect(validate(h)).toBe(h);
    const bad = (points: number[], offsets: number[]): string => {
      try {
        validate({ points: Float32Array.from(points), offsets: Uint32Array.from(offsets), dropped: 0 });
      } catch (error) {
        expect(error).toBeInstanceOf(HairstyleError);
        return (error as Error).message;
      }
      return 'valid';
    };
    expect(bad([0, 0, 0, 1, 0, 0, 1, NaN, 0], [0, 2, 3])).toBe('Strand 1 has a non-finite coordinate at point 0');
    expect(bad([0, 0, 0, 1, 0, 0, 1, 1, 0], [0, 2, 3])).toBe('Strand 1 has 1 point(s); at least 2 are needed');
    expect(bad([0, 0, 0, 1, 0, 0, 1, 1, 0, 1, 1, 0], [0, 2, 4])).toBe('Strand 1 has zero length (all its points coincide)');
    expect(bad([], [0])).toBe('Hairstyle has no strands');
    expect(bad([0, 0, 0, 1, 0, 0], [0, 3])).toBe('Offsets must be non-decreasing and end at the point count 2');
  });
});

describe('reference files written by Python', () => {
  it('every reader reads them back exactly', () => {
    // %.9g text is exact for float32, so the text formats read back bit for bit too.
    for (const ext of ['.hair', '.data', '.obj', '.ply']) {
      const h = readHairstyle(`sample${ext}`, reference(ext));
      expectSameStrands(h, sample);
      expect(h.dropped).toBe(0);
      expect(h.width, ext).toEqual(ext === '.hair' ? sample.width : undefined); // only .hair holds widths
      expect([h.rootUv, h.guide]).toEqual([undefined, undefined]);
    }
  });

  it('every writer writes the same bytes as Python', () => {
    expect(doc.formats.slice().sort()).toEqual(['.data', '.hair', '.obj', '.ply', '.usda']);
    for (const ext of doc.formats) {
      const got = writeHairstyle(`sample${ext}`, sample);
      expect(Buffer.from(got).toString('hex'), ext).toBe(Buffer.from(reference(ext)).toString('hex'));
    }
  });

  it('the text writers report rising progress to 1 and write the same bytes while they do', () => {
    // Enough points for several reports (WriteProgress reports every 65,536).
    const n = 3000;
    const big = fromDense(n, 100, Float32Array.from({ length: n * 300 }, (_, i) => Math.sin(i) * 0.2));
    for (const [ext, options] of [['.usda', {}], ['.obj', {}], ['.ply', { ascii: true }]] as const) {
      const heard: number[] = [];
      const got = writeHairstyle(`big${ext}`, big, { ...options, progress: (f) => heard.push(f) });
      expect(heard.length, ext).toBeGreaterThan(1);
      expect(heard.every((f, i) => f > 0 && f <= 1 && (i === 0 || f > heard[i - 1])), ext).toBe(true);
      expect(heard.at(-1), ext).toBeGreaterThan(0.75);
      expect(Buffer.from(got).equals(Buffer.from(writeHairstyle(`big${ext}`, big, options))), ext).toBe(true);
    }
  });

  it('ascii .ply writes the numbers Python writes', () => {
    // No ascii .ply among the reference files: its header is the binary one's and its vertex
    // rows are the .obj's `v` lines, so both come from Python's bytes.
    const binary = text(reference('.ply'));
    const header = binary.slice(0, binary.indexOf('end_header\n') + 11).replace('binary_little_endian', 'ascii');
    const rows = text(reference('.obj')).split('\n').filter((l) => l.startsWith('v ')).map((l) => `${l.slice(2)}\n`);
    const edges: string[] = [];
    for (let s = 0; s + 1 < sample.offsets.length; s++) {
      for (let q = sample.offsets[s]; q + 1 < sample.offsets[s + 1]; q++) edges.push(`${q} ${q + 1}\n`);
    }
    expect(text(writeHairstyle('sample.ply', sample, { ascii: true }))).toBe(header + rows.join('') + edges.join(''));
  });

  it('usda without extras gives every strand the default width', () => {
    const plain: Hairstyle = { points: sample.points, offsets: sample.offsets, dropped: 0 };
    const usda = text(writeHairstyle('plain.usda', plain));
    expect(usda).not.toContain('groom_guide');
    expect(usda).not.toContain('groom_root_uv');
    expect(usda).not.toContain('groom_closest_guides');
    const widths = /float\[\] widths = \[(.*?)\]/.exec(usda)?.[1].split(', ');
    expect(widths?.[0]).toBe('9.99999975e-05'); // float32(1e-4) at the root, as Python
    expect(text(writeHairstyle('w.usda', plain, { defaultWidth: 2e-5 }))).toContain('widths = [1.99999995e-05, ');
  });
});

describe('withGuides', () => {
  it('appends the guides after the strands, flagged, with their uv, as tress generate --with-guides', () => {
    const dense = fromDense(2, 3, Float32Array.from({ length: 18 }, (_, i) => i), { rootUv: Float32Array.from([0, 1, 2, 3]) });
    const h = withGuides(dense, Float32Array.from({ length: 9 }, (_, i) => 100 + i), Float32Array.from([4, 5]), 3);
    expect(Array.from(h.offsets)).toEqual([0, 3, 6, 9]);
    expect(Array.from(h.guide ?? [])).toEqual([0, 0, 1]);
    expect(Array.from(h.rootUv ?? [])).toEqual([0, 1, 2, 3, 4, 5]);
    expect(h.points[18]).toBe(100);
    expect(text(writeHairstyle('g.usda', h))).toContain('def BasisCurves "Guides"');
    expect(() => withGuides({ ...dense, rootUv: undefined }, new Float32Array(9), new Float32Array(2), 3)).toThrow(HairstyleError);
  });
});

describe('round trips', () => {
  it('.hair keeps one width in its header, a real hair\'s when the hairstyle has none', () => {
    const plain: Hairstyle = { points: sample.points, offsets: sample.offsets, dropped: 0 };
    const bytes = writeHairstyle('a.hair', plain);
    expect(bytes.length).toBe(128 + 2 * strandCount(plain) + 12 * pointCount(plain)); // no thickness array
    const once = readHairstyle('a.hair', bytes);
    expect(once.width).toEqual(new Float32Array(strandCount(plain)).fill(Math.fround(DEFAULT_WIDTH)));
    expect(writeHairstyle('b.hair', once)).toEqual(bytes); // saved again: the same file, not a larger one
  });

  const awkward: Hairstyle = {
    points: Float32Array.from([1 / 3, 1e-38, -3.4028235e38, Math.PI, 1e-45, 16777217, 1234567.125, -0, 2.5]),
    offsets: Uint32Array.from([0, 3]),
    width: Float32Array.from([7e-5]),
    dropped: 0,
  };
  for (const [name, options] of [['a.data', {}], ['a.hair', {}], ['a.obj', {}], ['a.ply', {}],
    ['ascii.ply', { ascii: true }]] as const) {
    it(`${name} reads back what was written`, () => {
      for (const h of [sample, awkward]) {
        const back = readHairstyle(name, writeHairstyle(name, h, options));
        expectSameStrands(back, h);
        if (name.endsWith('.hair')) expect(back.width).toEqual(h.width);
      }
    });
  }

  it('format lists', () => {
    expect(READ_FORMATS).toEqual(['.data', '.hair', '.obj', '.ply', '.bin', '.tfx']);
    expect(WRITE_FORMATS).toEqual(['.data', '.hair', '.obj', '.ply', '.usda']);
  });
});

describe('writers refuse', () => {
  it('an invalid hairstyle, a strand .hair cannot hold, an unknown extension', () => {
    const nan: Hairstyle = { points: Float32Array.from([0, 0, 0, NaN, 0, 0]), offsets: Uint32Array.from([0, 2]), dropped: 0 };
    expect(() => writeHairstyle('bad.data', nan)).toThrow(new HairstyleError('Strand 0 has a non-finite coordinate at point 1'));
    const line = Float32Array.from({ length: 3 * 65537 }, (_, i) => Math.floor(i / 3));
    const long: Hairstyle = { points: line, offsets: Uint32Array.from([0, 65537]), dropped: 0 };
    expect(() => writeHairstyle('long.hair', long))
      .toThrow('long.hair: strand 0 has 65537 points; .hair stores at most 65536 per strand (u16 segment counts)');
    expect(() => writeHairstyle('out.bin', sample)).toThrow("out.bin: cannot write '.bin' files; writable: .data, .hair, .obj, .ply, .usda");
    expect(readError('hair.abc', new Uint8Array(4)).message)
      .toBe("hair.abc: cannot read '.abc' files; readable: .data, .hair, .obj, .ply, .bin, .tfx");
    expect(readError('.hair', new Uint8Array(4)).reason).toMatch(/^cannot read '' files/); // as Path.suffix
  });
});

describe('malformed files', () => {
  it('every proper prefix of a binary reference file fails with an offset', () => {
    for (const ext of ['.data', '.hair', '.ply']) {
      const bytes = reference(ext);
      for (let cut = 0; cut < bytes.length; cut++) {
        const error = readError(`sample${ext}`, bytes.subarray(0, cut));
        expect(error.offset, `${ext} cut at ${cut}`).not.toBeNull();
      }
    }
  });

  it('with the messages Python gives for every prefix', () => {
    // sha256 of the "\n"-joined str(FormatError) of formats.<reader>(data[:cut], "sample<ext>")
    // for every cut, computed once with tress.formats.
    const digests: Record<string, string> = {
      '.data': '38211c7d53b2d2abf7eda2f39627313dc086530323c893974e9d5c5be8dd0406',
      '.hair': 'c755c2372690a3c216b8d3743a487acd9cc090d7771fe1ffa04856d8859c4ea3',
      '.ply': 'bf6d06758938bd843e13c2f91b0b748d1004a553dec273678ae501e644e330f0',
    };
    for (const [ext, digest] of Object.entries(digests)) {
      const bytes = reference(ext);
      const messages = Array.from({ length: bytes.length }, (_, cut) => readError(`sample${ext}`, bytes.subarray(0, cut)).message);
      expect(createHash('sha256').update(messages.join('\n')).digest('hex'), ext).toBe(digest);
    }
  });

  it('text files cut anywhere read a valid prefix or fail with a FormatError', () => {
    const files: [string, Uint8Array][] = [['sample.obj', reference('.obj')],
      ['ascii.ply', writeHairstyle('ascii.ply', sample, { ascii: true })],
      ['Bangs_100_ascii.ply', fixture('Bangs_100_ascii.ply').subarray(0, 3000)]];
    for (const [name, bytes] of files) {
      for (let cut = 0; cut < bytes.length; cut++) outcome(name, bytes.subarray(0, cut));
    }
  });

  it('flipped bits in every fixture read or fail with a FormatError', () => {
    const names = ['Bangs_100.bin', 'Bangs_100.data', 'Bangs_100.hair', 'Bangs_100_ascii.ply', 'Bangs_100_binary.ply', 'Curly_100.ply'];
    const sources = [...names.map((n): [string, Uint8Array] => [n, fixture(n)]),
      ...['.data', '.hair', '.obj', '.ply'].map((e): [string, Uint8Array] => [`sample${e}`, reference(e)])];
    let state = 2024;
    const next = (n: number): number => {
      state = (Math.imul(state, 1664525) + 1013904223) >>> 0;
      return state % n;
    };
    const counts = { ok: 0, error: 0 };
    for (let i = 0; i < 400; i++) {
      const [name, source] = sources[i % sources.length];
      const bytes = source.slice();
      for (let flips = 1 + next(5); flips > 0; flips--) {
        const at = next(2) ? next(Math.min(256, bytes.length)) : next(bytes.length); // headers live up front
        bytes[at] ^= 1 << next(8);
      }
      counts[outcome(name, bytes) === 'ok' ? 'ok' : 'error']++;
    }
    expect(counts.ok).toBeGreaterThan(0);
    expect(counts.error).toBeGreaterThan(0);
  });

  it('give the messages Python gives (tests/vectors/errors.json)', () => {
    // Bytes built and messages computed by tress_export.error_vectors, which runs tress.formats:
    // the page shows the message `tress inspect` would.
    const { files } = readVectors<{ files: { name: string; bytes: string; message: string }[] }>('errors.json');
    for (const { name, bytes, message } of files) {
      expect(readError(name, new Uint8Array(Buffer.from(bytes, 'base64'))).message, message).toBe(message);
    }
    expect(files.filter((f) => f.bytes === '').map((f) => f.name)).toEqual(READ_FORMATS.map((ext) => `empty${ext}`));
  });

  it('zero-length and single-point strands are dropped and counted', () => {
    const roots = readHairstyle('roots.data', dataFile([eye, [[0, 0, 0]], [], [[2, 0, 0], [0, 2, 0]]]));
    expect([roots.dropped, Array.from(roots.offsets)]).toEqual([2, [0, 3, 5]]);
    expect(Array.from(roots.points.subarray(9))).toEqual([2, 0, 0, 0, 2, 0]);
    // Root-only strands (all points equal) are dropped and counted as single-point ones are.
    const flat = readHairstyle('flat.data', dataFile([eye, [[1, 1, 1], [1, 1, 1], [1, 1, 1], [1, 1, 1]], [[2, 0, 0], [0, 2, 0]]]));
    expect([flat.dropped, Array.from(flat.offsets)]).toEqual([1, [0, 3, 5]]);
    const obj = readHairstyle('flat.obj', ascii('v 0 0 0\nv 1 0 0\nv 5 5 5\nl 1 2\nl 3 3\n'));
    expect([obj.dropped, obj.offsets.length - 1]).toEqual([1, 1]);
  });
});

describe('layouts', () => {
  const points = [[0, 0, 0], [1, 1, 0], [2, 4, 0], [3, 9, 0], [4, 16, 0], [5, 25, 0], [6, 36, 0]];
  const vertices = points.map((p) => `v ${p.join(' ')}\n`).join('');

  it('obj chains, pairs, negative and forward indices', () => {
    const want = [0, 1, 2, 3, 4, 5, 6].flatMap((i) => points[i]);
    const files = {
      chains: `${vertices}l 1 2 3 4\nl 5 6 7\n`,
      pairs: `${vertices}l 1 2\nl 2 3\nl 3 4\nl 5 6\nl 6 7\n`,
      mixed: `${vertices}l 1 2 3\nl 3 4\nl 5/1 6/2\nl 6 7\n`,
      negative: `${vertices}l -7 -6 -5 -4\nl -3 -2\nl -2 -1\n`,
      interleaved: 'v 0 0 0\nv 1 1 0\nl -2 -1\nv 2 4 0\nl -2 -1\nv 3 9 0\nl 3 4\nv 4 16 0\nv 5 25 0\nv 6 36 0\nl -3 -2 -1\n',
      noise: `# hair\nmtllib a.mtl\no hair\nl 1 2 3 4\n${vertices}vn 0 1 0\nf 1 2 3\nusemtl m\ng g\nl 5 6 7\n`,
    };
    for (const [name, source] of Object.entries(files)) {
      const h = readHairstyle(`${name}.obj`, ascii(source));
      expect(Array.from(h.offsets), name).toEqual([0, 4, 7]);
      expect(Array.from(h.points), name).toEqual(want);
    }
  });

  it('vertex-only ply (HAAR), in all three encodings', () => {
    const n = 300;
    const xyz = Float32Array.from({ length: 3 * n }, (_, i) => (i % 3 === 0 ? i : Math.sqrt(i)));
    const header = (format: string): string => `ply\nformat ${format} 1.0\nelement vertex ${n}\n`
      + 'property float x\nproperty float y\nproperty float z\nend_header\n';
    const big = new Uint8Array(4 * xyz.length);
    xyz.forEach((v, i) => new DataView(big.buffer).setFloat32(4 * i, v, false));
    const rows = Array.from({ length: n }, (_, i) => `${Array.from(xyz.subarray(3 * i, 3 * i + 3), (v) => formatG(v, 9)).join(' ')}\n`);
    const files = {
      little: concat(ascii(header('binary_little_endian')), floats(xyz)),
      big: concat(ascii(header('binary_big_endian')), big),
      ascii: ascii(header('ascii') + rows.join('')),
    };
    for (const [name, bytes] of Object.entries(files)) {
      const h = readHairstyle(`${name}.ply`, bytes);
      expect(h.points, name).toEqual(xyz);
      expect(Array.from(h.offsets)).toEqual([0, 100, 200, 300]);
      expect(strandCount(readHairstyle(`${name}.ply`, bytes, { pointsPerStrand: 50 }))).toBe(6);
      expect(readError(`${name}.ply`, bytes, 7).reason).toBe('vertex-only PLY with 300 vertices cannot hold strands of 7 points');
    }
  });

  it('ply list elements it does not need are skipped', () => {
    const asciiPly = 'ply\nformat ascii 1.0\ncomment a face we do not need\nelement vertex 3\n'
      + 'property float x\nproperty float y\nproperty float z\n'
      + 'element face 1\nproperty list uchar int vertex_indices\n'
      + 'element edge 2\nproperty int vertex1\nproperty int vertex2\nend_header\n'
      + '0 0 0\n1 0 0\n1 1 0\n3 0 1 2\n0 1\n1 2\n';
    expect(Array.from(readHairstyle('face.ply', ascii(asciiPly)).offsets)).toEqual([0, 3]);
    const vertex = 'element vertex 2\nproperty float x\nproperty float y\nproperty float z\n';
    const edge = 'element edge 1\nproperty int vertex1\nproperty int vertex2\n';
    const face = 'element face 1\nproperty list uchar int vertex_indices\n';
    const rows = concat(floats([1, 0, 0, 0, 1, 0]), pack(['i', 0], ['i', 1]), Uint8Array.from([3]), new Uint8Array(12));
    const tail = concat(ascii(`ply\nformat binary_little_endian 1.0\n${vertex}${edge}${face}end_header\n`), rows);
    expect(Array.from(readHairstyle('tail.ply', tail).offsets)).toEqual([0, 2]);
  });

  it('ply edges alone give the hapPLY strands', () => {
    const source = text(fixture('Bangs_100_ascii.ply'));
    const [header, body] = source.split('end_header\n');
    const lines = body.split('\n');
    const edgesOnly = `${header.replace('element strand 100\nproperty ushort nsegs\n', '')}end_header\n`
      + [...lines.slice(0, 1165), ...lines.slice(1265)].join('\n');
    expectSameStrands(readHairstyle('edges.ply', ascii(edgesOnly)), readHairstyle('b.data', fixture('Bangs_100.data')));
  });

  it('.hair with all five arrays, and with defaults only', () => {
    const counts = [3, 2, 4];
    const p = 9;
    const xyz = Array.from({ length: 3 * p }, (_, i) => i * i);
    const thickness = [1, 99, 99, 2, 99, 3, 99, 99, 99]; // only each root's becomes the width
    const all = concat(hairHeader(3, p, 31, 0, 1), pack(...counts.map((c): ['H', number] => ['H', c - 1])),
      floats(xyz), floats(thickness), floats(Array(p).fill(0.5)), floats(Array(3 * p).fill(0.25)));
    const h = readHairstyle('all.hair', all);
    expect([Array.from(h.offsets), Array.from(h.points), Array.from(h.width ?? [])])
      .toEqual([[0, 3, 5, 9], xyz, [1, 2, 3]]);
    expect(readError('short.hair', all.subarray(0, all.length - 12)).offset).toBe(4);
    const grid = floats(Array.from({ length: 24 }, (_, i) => i));
    const defaults = readHairstyle('d.hair', concat(hairHeader(2, 8, 2, 3, 0.02), grid));
    expect([Array.from(defaults.offsets), Array.from(defaults.width ?? [])]).toEqual([[0, 4, 8], [Math.fround(0.02), Math.fround(0.02)]]);
  });

  it('.tfx positions', () => {
    const xyz = Array.from({ length: 36 }, (_, i) => Math.floor(i / 3) + 1 + (i % 3));
    const positions = Array.from({ length: 12 }, (_, v) => [...xyz.slice(3 * v, 3 * v + 3), 1]).flat();
    const tfx = concat(tfxHeader(4, 3, 4, 160), floats(positions));
    const h = readHairstyle('s.tfx', tfx);
    expect([Array.from(h.offsets), Array.from(h.points)]).toEqual([[0, 4, 8, 12], xyz]);
  });
});

describe('hairutil fixtures', () => {
  // `tress inspect FILE --json`: strands, points, fewest and most points per strand, dropped.
  const inspected: Record<string, [number, number, number, number, number]> = {
    'Bangs_100.bin': [100, 1165, 5, 21, 0],
    'Bangs_100.data': [100, 1165, 5, 21, 0],
    'Bangs_100.hair': [100, 1165, 5, 21, 0],
    'Bangs_100_ascii.ply': [100, 1165, 5, 21, 0],
    'Bangs_100_binary.ply': [100, 1165, 5, 21, 0],
    'Curly_100.ply': [100, 2528, 10, 47, 0],
  };
  for (const [name, want] of Object.entries(inspected)) {
    it(`${name} reads as Python reads it`, () => {
      const h = readHairstyle(name, fixture(name));
      const counts = Array.from(h.offsets.subarray(1), (end, s) => end - h.offsets[s]);
      expect([strandCount(h), pointCount(h), Math.min(...counts), Math.max(...counts), h.dropped]).toEqual(want);
    });
  }

  it('the five Bangs files agree point for point', () => {
    const data = readHairstyle('Bangs_100.data', fixture('Bangs_100.data'));
    for (const name of ['Bangs_100.bin', 'Bangs_100.hair', 'Bangs_100_ascii.ply', 'Bangs_100_binary.ply']) {
      expectSameStrands(readHairstyle(name, fixture(name)), data);
    }
    // Flags 3 (segments + points): the default thickness 1 is every strand's width.
    expect(readHairstyle('Bangs_100.hair', fixture('Bangs_100.hair')).width).toEqual(new Float32Array(100).fill(1));
  });
});
