// C's "%.<p>g", which the Python writers use for every number in text files ("%.9g": enough
// digits that any float32 reads back exactly). JS's toExponential rounds an exact tie away from
// zero, where C and Python round it to even (1234567.125 -> "1234567.12" at 9 digits), so a tie
// is detected and redone; everything else toExponential already rounds correctly.

const FRACTION_BITS = 52n;
// Written out, so each is the exact double (every power of ten to 1e22 is one).
const POW10 = [1, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
  1e17, 1e18, 1e19, 1e20, 1e21, 1e22];
// Four times a product's rounding error relative to its value (2^-53), for safety.
const SCALED_ERROR = 2 ** -51;
const bits = new DataView(new ArrayBuffer(8));

/** `x` as printf("%.{precision}g", x) and Python's `"%.{precision}g" % x` write it. */
export function formatG(x: number, precision: number): string {
  if (!Number.isFinite(x)) return Number.isNaN(x) ? 'nan' : x > 0 ? 'inf' : '-inf';
  const sign = x < 0 || Object.is(x, -0) ? '-' : '';
  if (x === 0) return `${sign}0`;
  const p = Math.max(1, Math.trunc(precision)); // C takes precision 0 as 1
  const [digits, exponent] = roundHalfEven(Math.abs(x), p);
  if (exponent < -4 || exponent >= p) {
    const fraction = trimZeros(digits.slice(1));
    const e = String(Math.abs(exponent)).padStart(2, '0');
    return `${sign}${digits[0]}${fraction ? `.${fraction}` : ''}e${exponent < 0 ? '-' : '+'}${e}`;
  }
  const whole = exponent >= 0 ? digits.slice(0, exponent + 1) : '0';
  const fraction = trimZeros(exponent >= 0 ? digits.slice(exponent + 1) : '0'.repeat(-exponent - 1) + digits);
  return `${sign}${whole}${fraction ? `.${fraction}` : ''}`;
}

/** The p significant digits of a > 0 rounded half to even, and the decimal exponent of the first. */
function roundHalfEven(a: number, p: number): [string, number] {
  const quick = scaledDigits(a, p);
  if (quick !== null) return quick;
  const rounded = splitExponential(a.toExponential(p - 1));
  const longer = a.toExponential(p);
  // A tie needs a to be exactly a (p + 1)-digit decimal ending in 5: then `longer` is a itself.
  if (!/5e/.test(longer) || Number(longer) !== a || !isExactly(longer, a)) return rounded;
  const [digits, exponent] = splitExponential(longer);
  const down = digits.slice(0, p);
  return Number(down[p - 1]) % 2 === 0 ? [down, exponent] : rounded;
}

/**
 * roundHalfEven's digits from a scaled to p integer digits in doubles, or null where that cannot
 * be trusted: a scaled by an exact power of ten is within 10^p 2^-53 of the true product, so its
 * rounding is the true one unless its fraction lies that close to a half (a possible tie).
 */
function scaledDigits(a: number, p: number): [string, number] | null {
  if (p > 15) return null;
  let exponent = Math.floor(Math.log10(a));
  for (let tries = 0; tries < 2; tries++) {
    const k = p - 1 - exponent;
    if (k < -22 || k > 22) return null;
    const scaled = k >= 0 ? a * POW10[k] : a / POW10[-k];
    // log10 can miss by one next to a power of ten.
    if (scaled < POW10[p - 1]) { exponent -= 1; continue; }
    if (scaled >= POW10[p]) { exponent += 1; continue; }
    const whole = Math.floor(scaled);
    if (Math.abs(scaled - whole - 0.5) <= POW10[p] * SCALED_ERROR) return null;
    const digits = scaled - whole > 0.5 ? whole + 1 : whole;
    return digits === POW10[p] ? [String(digits / 10), exponent + 1] : [String(digits), exponent];
  }
  return null;
}

/** Point `i` (of x, y, z, ...) of `points` as three %.9g numbers between `separator`s: how the
 * text writers write a position. */
export function formatPoint(points: ArrayLike<number>, i: number, separator: string): string {
  return `${formatG(points[3 * i], 9)}${separator}${formatG(points[3 * i + 1], 9)}${separator}${formatG(points[3 * i + 2], 9)}`;
}

/** `text` without its trailing zeros. */
function trimZeros(text: string): string {
  let end = text.length;
  while (end > 0 && text.charCodeAt(end - 1) === 48) end--;
  return text.slice(0, end);
}

function splitExponential(text: string): [string, number] {
  const [mantissa, exponent] = text.split('e');
  return [mantissa.replace('.', ''), Number(exponent)];
}

/** Whether the decimal `text` ("d.ddde+X") is exactly the double a > 0, compared as integers. */
function isExactly(text: string, a: number): boolean {
  const [digits, exponent] = splitExponential(text);
  const decimalExponent = exponent - (digits.length - 1);
  bits.setFloat64(0, a);
  const word = bits.getBigUint64(0);
  const biased = Number(word >> FRACTION_BITS);
  const fraction = word & ((1n << FRACTION_BITS) - 1n);
  // a = mantissa * 2^binaryExponent; subnormals (biased 0) have no implicit leading bit.
  const mantissa = biased === 0 ? fraction : fraction | (1n << FRACTION_BITS);
  const binaryExponent = (biased === 0 ? 1 : biased) - 1075;
  let left = BigInt(digits);
  let right = mantissa;
  if (decimalExponent >= 0) left *= 10n ** BigInt(decimalExponent);
  else right *= 10n ** BigInt(-decimalExponent);
  if (binaryExponent >= 0) right <<= BigInt(binaryExponent);
  else left <<= BigInt(-binaryExponent);
  return left === right;
}
