// What the browser tests share: their command line (--master PATH --node-modules DIR
// [--screenshots DIR]) and Chromium (Debian's, or RIBO_CHROMIUM) through playwright-core from the
// report viewer's npm packages.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';

function Argument(name, fallback) {
  const i = process.argv.indexOf(name);
  return i > 0 ? process.argv[i + 1] : fallback;
}

export const master = path.resolve(Argument('--master', ''));
export const nodeModules = path.resolve(Argument('--node-modules', ''));
export const screenshots = Argument('--screenshots', null);
export const chromiumPath = process.env.RIBO_CHROMIUM || '/usr/bin/chromium';
assert.ok(master && nodeModules, 'usage: --master PATH --node-modules DIR');
assert.ok(fs.existsSync(chromiumPath), `${chromiumPath} is missing: apt-get install chromium`);
export const { chromium } = createRequire(path.join(nodeModules, 'x.js'))('playwright-core');
