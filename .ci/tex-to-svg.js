// Renders a `dynsym latex` fragment (its align* blocks, one under the other) to one SVG with
// MathJax, on a white background, with the LaTeX source kept in <desc> (a test compares it
// with the current output). Usage: node .ci/tex-to-svg.js IN.tex OUT.svg
// MathJax is looked up the usual way (NODE_PATH); .ci/readme-picture installs it.
'use strict';
const fs = require('fs');
const { mathjax } = require('mathjax-full/js/mathjax.js');
const { TeX } = require('mathjax-full/js/input/tex.js');
const { SVG } = require('mathjax-full/js/output/svg.js');
const { liteAdaptor } = require('mathjax-full/js/adaptors/liteAdaptor.js');
const { RegisterHTMLHandler } = require('mathjax-full/js/handlers/html.js');
const { AllPackages } = require('mathjax-full/js/input/tex/AllPackages.js');

const [input, output] = process.argv.slice(2);
const source = fs.readFileSync(input, 'utf8');
const bodies = (source.match(/\\begin\{align\*\}([\s\S]*?)\\end\{align\*\}/g) || [])
  .map((b) => b.replace(/^\\begin\{align\*\}\n?/, '').replace(/\n?\\end\{align\*\}$/, ''));
if (bodies.length === 0) {
  console.error(`${input}: no align* block`);
  process.exit(1);
}
const tex = '\\begin{align*}\n' + bodies.join(' \\\\[6pt]\n') + '\n\\end{align*}';

const adaptor = liteAdaptor();
RegisterHTMLHandler(adaptor);
const doc = mathjax.document('', {
  InputJax: new TeX({ packages: AllPackages }),
  OutputJax: new SVG({ fontCache: 'local' }),
});
const node = doc.convert(tex, { display: true, em: 16, ex: 8, containerWidth: 1600 });
let svg = adaptor.innerHTML(node);
if (svg.includes('data-mjx-error') || svg.includes('merror')) {
  console.error(`${input}: MathJax reports an error`);
  process.exit(1);
}
const [x, y, w, h] = svg.match(/viewBox="([^"]+)"/)[1].split(/\s+/).map(Number);
const pad = 400;
const escaped = source.replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;');
svg = svg
  .replace(/viewBox="[^"]+"/, `viewBox="${x - pad} ${y - pad} ${w + 2 * pad} ${h + 2 * pad}"`)
  .replace(/width="([\d.]+)ex"/, (_, v) => `width="${(Number(v) * (w + 2 * pad) / w).toFixed(3)}ex"`)
  .replace(/height="([\d.]+)ex"/, (_, v) => `height="${(Number(v) * (h + 2 * pad) / h).toFixed(3)}ex"`)
  .replace(/^<svg([^>]*)>/, (m) =>
    `${m}<desc>${escaped}</desc>` +
    `<rect x="${x - pad}" y="${y - pad}" width="${w + 2 * pad}" height="${h + 2 * pad}" fill="white"/>`);
fs.writeFileSync(output, '<?xml version="1.0" encoding="UTF-8"?>\n' + svg + '\n');
console.log(`${output}: ${svg.length} bytes`);
