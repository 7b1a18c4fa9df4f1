// A `node --test` reporter for `cargo xtask test`: after the run, one line per test file,
// `# xtask: N passed in FILE`, so that a file that ran nothing fails the run (node reports a file
// without tests as one passing test named after the file). Used beside the spec reporter.
export default async function* counts(source) {
  const passed = new Map();
  for await (const event of source) {
    const { type, data } = event;
    if (!data?.file || (type !== 'test:pass' && type !== 'test:fail')) continue;
    if (!passed.has(data.file)) passed.set(data.file, 0);
    const counts = type === 'test:pass' && !data.skip && !data.todo
      && data.details?.type !== 'suite' && data.name !== data.file;
    if (counts) passed.set(data.file, passed.get(data.file) + 1);
  }
  for (const [file, n] of passed) yield `# xtask: ${n} passed in ${file}\n`;
}
