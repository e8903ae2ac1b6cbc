// Reads the CSV files of `oba run` (docs/outputs.md): RFC 4180 with LF line
// ends, a header row of column names, optionally preceded by "# ..." lines
// (the trajectory's version line). A run stopped mid-write may leave an
// unfinished last line; like the project's own readers, it is left out.

export class CsvError extends Error {}

// std::to_chars spells the non-finite doubles so; they are values, not errors.
const special = { nan: NaN, inf: Infinity, '+inf': Infinity, '-inf': -Infinity };

// Splits text into records of fields, each with the line it starts on.
function records(text) {
  const out = [];
  let fields = [];
  let field = '';
  let quoted = false;
  let line = 1;
  let startLine = 1;
  let fieldStarted = false;
  for (let i = 0; i < text.length; ++i) {
    const c = text[i];
    if (quoted) {
      if (c === '"') {
        if (text[i + 1] === '"') {
          field += '"';
          ++i;
        } else {
          quoted = false;
          const next = text[i + 1];
          if (next !== undefined && next !== ',' && next !== '\n' && next !== '\r') {
            throw new CsvError(`line ${line}: text after a closing quote`);
          }
        }
      } else {
        if (c === '\n') ++line;
        field += c;
      }
    } else if (c === '"') {
      if (fieldStarted) throw new CsvError(`line ${line}: a quote inside an unquoted field`);
      quoted = true;
      fieldStarted = true;
    } else if (c === ',') {
      fields.push(field);
      field = '';
      fieldStarted = false;
    } else if (c === '\n') {
      if (field.endsWith('\r')) field = field.slice(0, -1);
      fields.push(field);
      out.push({ fields, line: startLine });
      fields = [];
      field = '';
      fieldStarted = false;
      startLine = ++line;
    } else {
      field += c;
      fieldStarted = true;
    }
  }
  // Whatever follows the last line feed is an unfinished record: left out.
  return out;
}

// Parses a CSV table. `required` lists the columns the caller cannot do
// without; every other column is kept too. Returns
//   { columns: [name...], rows: [[field...]...], column(name) -> Float64Array }
// where column() converts a column to numbers (a field that is not a number,
// nor nan or inf as the writers spell them, is an error naming its line).
export function parseTable(text, { file, required = [] }) {
  if (typeof text !== 'string' || text.length === 0) throw new CsvError(`${file} is empty`);
  if (text.includes('\0')) throw new CsvError(`${file} is not a text file`);
  let parsed;
  try {
    parsed = records(text);
  } catch (e) {
    throw new CsvError(`${file}: ${e.message}`);
  }
  const all = parsed.filter((r) => !(r.fields.length === 1 && r.fields[0] === ''));
  let h = 0;
  while (h < all.length && all[h].fields[0].startsWith('#')) ++h;
  if (h >= all.length) throw new CsvError(`${file} has no header row`);
  const columns = all[h].fields.map((f) => f.trim());
  const missing = required.filter((c) => !columns.includes(c));
  if (missing.length) {
    throw new CsvError(`${file}: missing column${missing.length > 1 ? 's' : ''} ${missing.join(', ')} ` +
      `(header: ${columns.join(',')})`);
  }
  const body = all.slice(h + 1);
  for (const r of body) {
    if (r.fields.length !== columns.length) {
      throw new CsvError(`${file}: line ${r.line} has ${r.fields.length} fields, the header has ${columns.length}`);
    }
  }
  const cache = new Map();
  const column = (name) => {
    if (cache.has(name)) return cache.get(name);
    const k = columns.indexOf(name);
    if (k < 0) throw new CsvError(`${file}: no column ${name}`);
    const values = new Float64Array(body.length);
    body.forEach((r, i) => {
      const s = r.fields[k].trim();
      const v = s === '' ? NaN : (special[s.toLowerCase()] ?? Number(s));
      if (Number.isNaN(v) && s.toLowerCase() !== 'nan') {
        throw new CsvError(`${file}: line ${r.line}, column ${name}: "${r.fields[k]}" is not a number`);
      }
      values[i] = v;
    });
    cache.set(name, values);
    return values;
  };
  return { columns, rows: body.map((r) => r.fields), column, has: (name) => columns.includes(name) };
}
