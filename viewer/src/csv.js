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

// A file without any quote has one record per line and fields between
// commas: it is read by slicing lines, with no string per field, which keeps
// a contacts file of hundreds of thousands of rows cheap. Returns records
// as records() does, but each holds its line's text instead of its fields.
function unquotedLines(text) {
  const lines = text.split('\n');
  lines.pop();  // the unfinished record after the last line feed, or ''
  return lines.map((l, i) => ({ text: l.endsWith('\r') ? l.slice(0, -1) : l, line: i + 1 }));
}

function countFields(text) {
  let n = 1;
  for (let i = text.indexOf(','); i >= 0; i = text.indexOf(',', i + 1)) ++n;
  return n;
}

// The k-th field of an unquoted line.
function fieldOf(text, k) {
  let start = 0;
  for (let j = 0; j < k; ++j) start = text.indexOf(',', start) + 1;
  const end = text.indexOf(',', start);
  return end < 0 ? text.slice(start) : text.slice(start, end);
}

// Parses a CSV table. `required` lists the columns the caller cannot do
// without; every other column is kept too. Returns
//   { columns: [name...], count, has(name), column(name) -> Float64Array }
// where column() converts a column to numbers (a field that is not a number,
// nor nan or inf as the writers spell them, is an error naming its line).
export function parseTable(text, { file, required = [] }) {
  if (typeof text !== 'string' || text.length === 0) throw new CsvError(`${file} is empty`);
  if (text.includes('\0')) throw new CsvError(`${file} is not a text file`);
  let all;
  let field;  // (record, k) -> the k-th field's text
  if (text.includes('"')) {
    try {
      all = records(text).filter((r) => !(r.fields.length === 1 && r.fields[0] === ''));
    } catch (e) {
      throw new CsvError(`${file}: ${e.message}`);
    }
    field = (r, k) => r.fields[k];
    for (const r of all) r.count = r.fields.length;
  } else {
    all = unquotedLines(text).filter((r) => r.text !== '');
    field = (r, k) => fieldOf(r.text, k);
    for (const r of all) r.count = countFields(r.text);
  }
  let h = 0;
  while (h < all.length && field(all[h], 0).startsWith('#')) ++h;
  if (h >= all.length) throw new CsvError(`${file} has no header row`);
  const columns = Array.from({ length: all[h].count }, (_, k) => field(all[h], k).trim());
  const missing = required.filter((c) => !columns.includes(c));
  if (missing.length) {
    throw new CsvError(`${file}: missing column${missing.length > 1 ? 's' : ''} ${missing.join(', ')} ` +
      `(header: ${columns.join(',')})`);
  }
  const body = all.slice(h + 1);
  for (const r of body) {
    if (r.count !== columns.length) {
      throw new CsvError(`${file}: line ${r.line} has ${r.count} fields, the header has ${columns.length}`);
    }
  }
  const cache = new Map();
  const column = (name) => {
    if (cache.has(name)) return cache.get(name);
    const k = columns.indexOf(name);
    if (k < 0) throw new CsvError(`${file}: no column ${name}`);
    const values = new Float64Array(body.length);
    body.forEach((r, i) => {
      const raw = field(r, k);
      const s = raw.trim();
      const v = s === '' ? NaN : (special[s.toLowerCase()] ?? Number(s));
      if (Number.isNaN(v) && s.toLowerCase() !== 'nan') {
        throw new CsvError(`${file}: line ${r.line}, column ${name}: "${raw}" is not a number`);
      }
      values[i] = v;
    });
    cache.set(name, values);
    return values;
  };
  return { columns, count: body.length, column, has: (name) => columns.includes(name) };
}
