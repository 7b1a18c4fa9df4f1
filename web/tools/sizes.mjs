#!/usr/bin/env node
/**
 * Prints raw and gzipped (level 9) sizes: `node web/tools/sizes.mjs WASM… -- JS…`, with a total
 * for each group.
 */
import { readFileSync } from 'node:fs';
import { gzipSync } from 'node:zlib';

const args = process.argv.slice(2);
const split = args.indexOf('--');
const groups = split < 0 ? [['wasm', args]] : [['wasm', args.slice(0, split)], ['js', args.slice(split + 1)]];
const kb = (n) => `${(n / 1024).toFixed(1)} KiB`.padStart(10);
for (const [name, files] of groups) {
  let raw = 0;
  let gz = 0;
  for (const file of files) {
    const bytes = readFileSync(file);
    const zipped = gzipSync(bytes, { level: 9 }).length;
    raw += bytes.length;
    gz += zipped;
    console.log(`${kb(bytes.length)} raw ${kb(zipped)} gzip  ${file}`);
  }
  console.log(`${kb(raw)} raw ${kb(gz)} gzip  = all ${name} (${files.length} files, ${raw} / ${gz} bytes)\n`);
}
