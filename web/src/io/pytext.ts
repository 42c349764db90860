// Python's text rules, for readers that must accept what Python's accept and for error reasons
// worded exactly as Python's (which quote bytes, strings and floats with repr()).

// str.split() / str.strip() whitespace: str.isspace(), which differs from JS's \s (it includes
// \x1c-\x1f and \x85, not \ufeff).
const WHITESPACE = '[\\t\\n\\x0b\\x0c\\r\\x1c-\\x1f \\x85\\xa0\\u1680\\u2000-\\u200a\\u2028\\u2029\\u202f\\u205f\\u3000]';
const SPLIT = new RegExp(`${WHITESPACE}+`);
const STRIP = new RegExp(`^${WHITESPACE}+|${WHITESPACE}+$`, 'g');
// float() and int() of a token without whitespace: ASCII digits, '_' between digits.
const DIGITS = '\\d(?:_?\\d)*';
const DECIMAL = new RegExp(`^[+-]?(?:${DIGITS}(?:\\.(?:${DIGITS})?)?|\\.${DIGITS})(?:[eE][+-]?${DIGITS})?$`);
const SPECIAL = /^[+-]?(?:inf|infinity|nan)$/i;
const INTEGER = new RegExp(`^[+-]?${DIGITS}$`);
const NON_PRINTABLE = /[\p{C}\p{Z}]/u; // what str.isprintable() refuses, but for ' '

/** Python's `s.split()`: the tokens between runs of whitespace. */
export function pySplit(s: string): string[] {
  // Most lines of a file have no whitespace but spaces: those split without the expression.
  return s.split(spacedAscii(s) ? ' ' : SPLIT).filter((token) => token !== '');
}

/** Whether `s` holds printable ASCII and spaces alone. */
function spacedAscii(s: string): boolean {
  for (let i = 0; i < s.length; i++) {
    const c = s.charCodeAt(i);
    if (c < 32 || c > 126) return false;
  }
  return true;
}

/** Python's `s.strip()`. */
export function pyStrip(s: string): string {
  return s.replace(STRIP, '');
}

/** Python's `float(token)`, or null where it raises ValueError. */
export function pyFloat(token: string): number | null {
  // Over digits, signs, points and exponents JS's Number() reads what float() reads, so the
  // regular expressions are only for tokens it refuses (underscores, inf, nan, junk).
  if (plainDecimal(token)) {
    const value = Number(token);
    if (!Number.isNaN(value)) return value;
  }
  if (SPECIAL.test(token)) {
    const value = token.replace(/^[+-]/, '').toLowerCase() === 'nan' ? NaN : Infinity;
    return token.startsWith('-') ? -value : value;
  }
  return DECIMAL.test(token) ? Number(token.replace(/_/g, '')) : null;
}

/** Whether a token is non-empty and of 0-9 . e E + - alone. */
function plainDecimal(token: string): boolean {
  if (token.length === 0) return false;
  for (let i = 0; i < token.length; i++) {
    const c = token.charCodeAt(i);
    // 0-9, '.', '+', '-', 'e', 'E'
    if (!((c >= 48 && c <= 57) || c === 46 || c === 43 || c === 45 || c === 101 || c === 69)) return false;
  }
  return true;
}

/** Python's `int(token)`, or null where it raises ValueError (exact up to 2^53). */
export function pyInt(token: string): number | null {
  return INTEGER.test(token) ? Number(token.replace(/_/g, '')) : null;
}

/** Python's `repr(x)` of a float: shortest round-trip digits, exponent outside 1e-4..1e16. */
export function pyFloatRepr(x: number): string {
  if (!Number.isFinite(x)) return Number.isNaN(x) ? 'nan' : x > 0 ? 'inf' : '-inf';
  const sign = x < 0 || Object.is(x, -0) ? '-' : '';
  if (x === 0) return `${sign}0.0`;
  // String() gives the same shortest digits as Python's repr, only laid out differently.
  const [mantissa, power = '0'] = String(Math.abs(x)).split('e');
  const point = mantissa.indexOf('.');
  const all = mantissa.replace('.', '');
  const lead = all.length - all.replace(/^0+/, '').length;
  const digits = all.slice(lead).replace(/0+$/, '');
  const exponent = (point < 0 ? mantissa.length : point) - 1 - lead + Number(power);
  if (exponent < -4 || exponent >= 16) {
    const e = String(Math.abs(exponent)).padStart(2, '0');
    const fraction = digits.length > 1 ? `.${digits.slice(1)}` : '';
    return `${sign}${digits[0]}${fraction}e${exponent < 0 ? '-' : '+'}${e}`;
  }
  if (exponent < 0) return `${sign}0.${'0'.repeat(-exponent - 1)}${digits}`;
  const whole = digits.slice(0, exponent + 1).padEnd(exponent + 1, '0');
  return `${sign}${whole}.${digits.slice(exponent + 1) || '0'}`;
}

/** Python's `repr(b)` of bytes, e.g. b'HAI\x00'. */
export function pyBytesRepr(b: Uint8Array): string {
  const quote = b.includes(0x27) && !b.includes(0x22) ? '"' : "'";
  let out = '';
  for (const byte of b) {
    const ch = String.fromCharCode(byte);
    if (ch === '\\' || ch === quote) out += `\\${ch}`;
    else if (ch === '\t') out += '\\t';
    else if (ch === '\n') out += '\\n';
    else if (ch === '\r') out += '\\r';
    else if (byte < 0x20 || byte >= 0x7f) out += `\\x${byte.toString(16).padStart(2, '0')}`;
    else out += ch;
  }
  return `b${quote}${out}${quote}`;
}

/** Python's `repr(s)` of a str, e.g. 'a\tb'. */
export function pyStrRepr(s: string): string {
  const quote = s.includes("'") && !s.includes('"') ? '"' : "'";
  let out = '';
  for (const ch of s) {
    const code = ch.codePointAt(0) as number;
    if (ch === '\\' || ch === quote) out += `\\${ch}`;
    else if (ch === '\t') out += '\\t';
    else if (ch === '\n') out += '\\n';
    else if (ch === '\r') out += '\\r';
    else if (ch !== ' ' && NON_PRINTABLE.test(ch)) {
      const [prefix, width] = code < 0x100 ? ['x', 2] : code < 0x10000 ? ['u', 4] : ['U', 8];
      out += `\\${prefix}${code.toString(16).padStart(width, '0')}`;
    } else out += ch;
  }
  return `${quote}${out}${quote}`;
}

/** Python's `repr(list_of_str)`, e.g. ['vertex_indices']. */
export function pyListRepr(items: string[]): string {
  return `[${items.map(pyStrRepr).join(', ')}]`;
}
