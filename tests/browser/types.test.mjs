// The type declarations of tetspray/three (web/three/SprayLoader.d.ts) type-check under tsc
// --strict against @types/three, used as tests/browser/types/three-usage.ts uses them.
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { test } from 'node:test';
import { root } from './helpers.mjs';

const tsc = path.join(root, 'node_modules', '.bin', 'tsc');
const why = ['typescript', '@types/three'].some((p) => !fs.existsSync(path.join(root, 'node_modules', p)))
  ? 'node_modules lacks typescript or @types/three (scripts/setup runs npm ci)' : false;
if (why) console.log(`# type check skipped: ${why}`);

test('tetspray/three type-checks under tsc --strict', { skip: why }, () => {
  try {
    execFileSync(tsc, ['-p', path.join(root, 'tests', 'browser', 'types')], { cwd: root, encoding: 'utf8' });
  } catch (e) {
    assert.fail(`tsc failed:\n${e.stdout}${e.stderr}`);
  }
});
