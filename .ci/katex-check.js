// Renders every align* block of the given LaTeX files with KaTeX (throwOnError, displayMode),
// so that invalid output fails. Usage: node .ci/katex-check.js FILE...
// Files up to 200 kB are rendered in full (HTML and MathML); larger ones to MathML only, which
// parses and builds the same formulas about ten times faster.
// KaTeX is looked up the usual way (NODE_PATH); .ci/run installs it under target/katex.
'use strict';
const fs = require('fs');
const katex = require('katex');

let failed = 0;
for (const file of process.argv.slice(2)) {
  const text = fs.readFileSync(file, 'utf8');
  const blocks = text.match(/\\begin\{align\*\}[\s\S]*?\\end\{align\*\}/g) || [];
  if (blocks.length === 0) {
    console.error(`${file}: no align* block`);
    failed++;
    continue;
  }
  const output = text.length <= 2e5 ? 'htmlAndMathml' : 'mathml';
  const start = process.hrtime.bigint();
  let bytes = 0;
  blocks.forEach((block, i) => {
    try {
      bytes += katex.renderToString(block, { throwOnError: true, displayMode: true, output }).length;
    } catch (e) {
      console.error(`${file}: block ${i + 1}: ${e.message}`);
      failed++;
    }
  });
  const ms = Number(process.hrtime.bigint() - start) / 1e6;
  console.log(`${file}: ${blocks.length} blocks, ${text.length} bytes of LaTeX, ` +
    `${bytes} bytes of ${output}, ${ms.toFixed(0)} ms, katex ${katex.version}`);
}
process.exit(failed ? 1 : 0);
