// A plain MDF 4.10 file of any size, written block by block straight to disk: one sorted
// channel group, a float64 master `time`, the log's channels as float64, then `extra`
// float32 channels (`Sig_000`, …, unit V) that no mapping uses. The records go into
// `##DT` blocks of `blockBytes` bytes (a record may straddle two) listed by one `##DL`.
// The log's rows repeat (`repeat` times, time running on) to make a big file from a small
// log. Used by the end-to-end test of a big file and by its memory benchmark.
import { open } from 'node:fs/promises';

const align = (n) => Math.ceil(n / 8) * 8;

/** A block: id, links, data; padded to 8 bytes. */
function block(id, links, data = Buffer.alloc(0)) {
  const length = 24 + 8 * links.length + data.length;
  const out = Buffer.alloc(align(length));
  out.write(`##${id}`, 0, 'latin1');
  out.writeBigUInt64LE(BigInt(length), 8);
  out.writeBigUInt64LE(BigInt(links.length), 16);
  links.forEach((l, i) => out.writeBigUInt64LE(BigInt(l), 24 + 8 * i));
  data.copy(out, 24 + 8 * links.length);
  return out;
}

const text = (s) => block('TX', [], Buffer.concat([Buffer.from(s, 'utf8'), Buffer.alloc(1)]));

/** A channel block: type 2 for the master; data type 4 (IEEE float, little-endian). */
function channel({ next, name, unit, master, offset, bits }) {
  const data = Buffer.alloc(72);
  data.writeUInt8(master ? 2 : 0, 0); // channel type
  data.writeUInt8(master ? 1 : 0, 1); // sync type: time
  data.writeUInt8(4, 2); // float, Intel
  data.writeUInt32LE(offset, 4);
  data.writeUInt32LE(bits, 8);
  return block('CN', [next, 0, name, 0, 0, 0, unit, 0], data);
}

/**
 * Writes `path`: `columns` is `[{ name, unit, values: Float64Array }]`, the first the time
 * [s]; gives `{ bytes, records, recordBytes }`.
 */
export async function writePlainMdf(path, { columns, extra = 0, repeat = 1, blockBytes = 4 << 20 }) {
  const [time, ...signals] = columns;
  const rows = time.values.length;
  const records = rows * repeat;
  const recordBytes = 8 * columns.length + 4 * extra;
  const dt = rows > 1 ? (time.values[rows - 1] - time.values[0]) / (rows - 1) : 1;
  const span = time.values[rows - 1] - time.values[0] + dt;
  // Metadata first, then the data list and its blocks.
  const blocks = [];
  let at = 64;
  const put = (b) => { const addr = at; blocks.push(b); at += b.length; return addr; };
  const hdAt = put(Buffer.alloc(104)); // filled in below
  const names = [...columns.map((c) => [c.name, c.unit]),
    ...Array.from({ length: extra }, (_, k) => [`Sig_${String(k).padStart(3, '0')}`, 'V'])];
  const texts = names.map(([n, u]) => [put(text(n)), put(text(u))]);
  let next = 0;
  for (let i = names.length - 1; i >= 0; i--) {
    const master = i === 0;
    const offset = i < columns.length ? 8 * i : 8 * columns.length + 4 * (i - columns.length);
    const bits = i < columns.length ? 64 : 32;
    next = put(channel({ next, name: texts[i][0], unit: texts[i][1], master, offset, bits }));
  }
  const cgData = Buffer.alloc(32);
  cgData.writeBigUInt64LE(BigInt(records), 8);
  cgData.writeUInt32LE(recordBytes, 24);
  const cgAt = put(block('CG', [0, next, 0, 0, 0, 0], cgData));
  const dataBytes = records * recordBytes;
  const pieces = Math.ceil(dataBytes / blockBytes);
  const dlData = Buffer.alloc(16);
  dlData.writeUInt8(1, 0); // equal length
  dlData.writeUInt32LE(pieces, 4);
  dlData.writeBigUInt64LE(BigInt(blockBytes), 8);
  const dlLength = align(24 + 8 * (1 + pieces) + 16);
  const dgAt = at;
  const dlAt = dgAt + 64;
  const firstPiece = dlAt + dlLength;
  const pieceAt = (k) => firstPiece + k * align(24 + blockBytes);
  put(block('DG', [0, cgAt, dlAt, 0], Buffer.alloc(8)));
  put(block('DL', [0, ...Array.from({ length: pieces }, (_, k) => pieceAt(k))], dlData));
  const hd = block('HD', [dgAt, 0, 0, 0, 0, 0], Buffer.alloc(32));
  hd.copy(blocks[0]);
  const id = Buffer.alloc(64);
  id.write('MDF     4.10    roadid  ', 0, 'latin1');
  id.writeUInt16LE(410, 28);
  const file = await open(path, 'w');
  try {
    await file.write(Buffer.concat([id, ...blocks]));
    // The records, one block at a time.
    const record = Buffer.alloc(recordBytes);
    let r = 0;
    for (let k = 0; k < pieces; k++) {
      const length = Math.min(blockBytes, dataBytes - k * blockBytes);
      const piece = Buffer.alloc(align(24 + length));
      piece.write('##DT', 0, 'latin1');
      piece.writeBigUInt64LE(BigInt(24 + length), 8);
      let filled = 24;
      // A record cut at the block's end goes on in the next block.
      while (filled < 24 + length) {
        const offsetInRecord = (k * blockBytes + filled - 24) % recordBytes;
        if (offsetInRecord === 0) {
          const row = r % rows;
          record.writeDoubleLE(time.values[row] + Math.floor(r / rows) * span, 0);
          signals.forEach((c, i) => record.writeDoubleLE(c.values[row], 8 + 8 * i));
          for (let e = 0; e < extra; e++) record.writeFloatLE(Math.sin(r * 1e-3 + e), 8 * columns.length + 4 * e);
          r++;
        }
        const n = Math.min(recordBytes - offsetInRecord, 24 + length - filled);
        record.copy(piece, filled, offsetInRecord, offsetInRecord + n);
        filled += n;
      }
      await file.write(piece);
    }
  } finally {
    await file.close();
  }
  const last = dataBytes - (pieces - 1) * blockBytes;
  return { bytes: pieceAt(pieces - 1) + align(24 + last), records, recordBytes };
}

/** The numeric columns of a CSV log (`name [unit]` headers; text columns left out), for
 * [`writePlainMdf`]. */
export function csvColumns(csv) {
  const [header, ...lines] = csv.trim().split('\n');
  const cells = lines.map((l) => l.split(','));
  return header.split(',').map((h, i) => {
    const m = h.trim().match(/^([^[]+?)\s*(?:\[(.*)\])?$/);
    return { name: m[1], unit: m[2] ?? '', values: Float64Array.from(cells, (c) => Number(c[i])) };
  }).filter((c) => c.values.every(Number.isFinite));
}
