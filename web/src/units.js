// The parameter table's register units (nm, um/s, m, Pa ...) shown in the units of the
// motion panel (mm, mm/s, bar), and numbers written so that they read back exactly.

// register unit -> [shown unit, shown value per register value]. Units not listed (gains,
// times in ms, counts, "u") are shown as the unit keeps them.
const SHOWN = {
  'nm': ['mm', 1e-6],
  'um/s': ['mm/s', 1e-3],
  'um/s^2': ['mm/s²', 1e-3],
  'm': ['mm', 1e3],
  'm/s': ['mm/s', 1e3],
  'm/s^2': ['mm/s²', 1e3],
  'm/s^3': ['mm/s³', 1e3],
  'Pa': ['bar', 1e-5],
  'Pa absolute': ['bar abs', 1e-5],
};

// A unit may carry a note after a comma ("m, 0 = rodless"): the note stays as it is.
function split(unit) {
  const comma = unit.indexOf(',');
  return comma < 0 ? [unit, ''] : [unit.slice(0, comma), unit.slice(comma)];
}

export function shownUnit(unit) {
  const [base, note] = split(unit);
  return SHOWN[base] ? SHOWN[base][0] + note : unit;
}

function factor(unit) {
  const [base] = split(unit);
  return SHOWN[base] ? SHOWN[base][1] : 1;
}

// The register value that a value typed in the shown unit stands for: f32 rows travel as
// float32 (the unit checks the rounded number), the integer types (i32, and the PLC
// objects' u16, i16, u32) as integers.
export function toRegister(row, shown) {
  const v = shown / factor(row.unit);
  return row.type === 'f32' ? Math.fround(v) : Math.round(v);
}

// The shortest decimal (in the shown unit) that writes back as the same register value:
// 0.06 rather than 0.0599999986 for a float32, 5 mm for 5000000 nm.
export function shownText(row, value) {
  const shown = value * factor(row.unit);
  if (value === 0) return '0';
  for (let digits = 1; digits <= 17; digits++) {
    const text = String(Number(shown.toPrecision(digits)));
    if (toRegister(row, Number(text)) === value) return text;
  }
  return String(shown);
}

// The row's range in the shown unit, for the input's hint and the page's own check.
export function shownRange(row) {
  const k = factor(row.unit);
  const lo = row.min * k, hi = row.max * k;
  return { lo: Math.min(lo, hi), hi: Math.max(lo, hi), text: `[${short(lo)}, ${short(hi)}] ${shownUnit(row.unit)}` };
}

function short(x) {
  return String(Number(x.toPrecision(6)));
}
