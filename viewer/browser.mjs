// Starts Debian's headless Chromium for render.mjs and the viewer tests.
//
// The machine reaches no network beyond the package registries, so Chromium
// runs with everything that would call home turned off, and with a fresh
// empty profile each time (removed by close()). Software WebGL (SwiftShader)
// draws the scene: there is no GPU.
import { access, constants, mkdtemp, rm } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';

export const chromiumPath = process.env.OBA_CHROMIUM ?? '/usr/bin/chromium';

export const chromiumFlags = [
  '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
];

// Why the browser cannot run here, or null when it can.
export async function browserMissing() {
  try {
    await access(chromiumPath, constants.X_OK);
  } catch {
    return `${chromiumPath} not found: install Debian's chromium package (scripts/setup.sh does)`;
  }
  try {
    await import('playwright-core');
  } catch {
    return 'playwright-core is not installed: run `npm ci` in viewer/ (scripts/setup.sh does)';
  }
  return null;
}

// Resolves to { context, page, close() }; the page has the given viewport.
export async function launch({ width = 1280, height = 720 } = {}) {
  const { chromium } = await import('playwright-core');
  const profile = await mkdtemp(path.join(os.tmpdir(), 'oba-chromium-'));
  let context;
  try {
    // A persistent context is how playwright takes a --user-data-dir of our own.
    context = await chromium.launchPersistentContext(profile, {
      executablePath: chromiumPath,
      headless: true,
      args: chromiumFlags,
      viewport: { width, height },
      deviceScaleFactor: 1,
    });
  } catch (e) {
    await rm(profile, { recursive: true, force: true });
    throw e;
  }
  const page = context.pages()[0] ?? (await context.newPage());
  return {
    context,
    page,
    close: async () => {
      await context.close();
      await rm(profile, { recursive: true, force: true });
    },
  };
}
