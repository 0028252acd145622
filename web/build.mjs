// Bundles the viewer (three.js, uPlot and src/) into one minified script that
// wingman writes into every replay.html and report.html. Usage:
//   node build.mjs --out PATH
import { existsSync, readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const outIndex = process.argv.indexOf('--out');
if (outIndex < 0 || !process.argv[outIndex + 1]) {
  console.error('build.mjs: expected --out PATH');
  process.exit(2);
}
const out = process.argv[outIndex + 1];
if (!existsSync(join(here, 'node_modules', 'esbuild'))) {
  console.error(`build.mjs: ${join(here, 'node_modules')} lacks esbuild: run scripts/setup.sh (it runs npm ci in web/)`);
  process.exit(1);
}
const esbuild = await import('esbuild');
await esbuild.build({
  entryPoints: [join(here, 'src', 'main.js')],
  bundle: true,
  minify: true,
  format: 'iife',
  target: ['es2020'],
  loader: { '.css': 'text' },
  legalComments: 'eof',
  outfile: out,
  logLevel: 'warning',
});
// the bundle goes inside a <script> element: it must never close one
const text = readFileSync(out, 'utf8');
if (/<\/script/i.test(text) || /<!--/.test(text)) {
  console.error(`build.mjs: ${out} contains "</script" or "<!--", which would end the page's script early`);
  process.exit(1);
}
