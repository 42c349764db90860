// C's "%.<p>g", which the Python writers use for every number in text files ("%.9g": enough
// digits that any float32 reads back exactly). JS's toExponential rounds an exact tie away from
// zero, where C and Python round it to even (1234567.125 -> "1234567.12" at 9 digits), so a tie
// is detected and redone; everything else toExponential already rounds correctly.

const FRACTION_BITS = 52n;
// Up to 12 digits the rounding error measured in doubles is within 2e-4 of the true one, in units
// of the last digit (10^p 2^-53), far inside the slack.
const QUICK_DIGITS = 12;
const TIE_SLACK = 1e-2;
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
  const text = a.toExponential(p - 1);
  const e = text.indexOf('e');
  const exponent = Number(text.slice(e + 1));
  const rounded: [string, number] = [p === 1 ? text[0] : text[0] + text.slice(2, e), exponent];
  // A tie leaves a rounding error of exactly half a unit in the last digit. The error measured in
  // doubles is that within TIE_SLACK where p is small and the unit a normal double: only then
  // can a value far from half a unit skip the exact test.
  const unit = 10 ** (exponent - p + 1);
  const quick = p <= QUICK_DIGITS && unit > 1e-290 && unit < 1e290;
  if (quick && Math.abs(Math.abs(a - Number(text)) / unit - 0.5) > TIE_SLACK) return rounded;
  const longer = a.toExponential(p);
  // A tie needs a to be exactly a (p + 1)-digit decimal ending in 5: then `longer` is a itself.
  if (!/5e/.test(longer) || Number(longer) !== a || !isExactly(longer, a)) return rounded;
  const [digits, longerExponent] = splitExponential(longer);
  const down = digits.slice(0, p);
  return Number(down[p - 1]) % 2 === 0 ? [down, longerExponent] : rounded;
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
