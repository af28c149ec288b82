// What every browser test needs: a server of its own (`sbcorla serve --port 0`), a headless
// Chromium (Debian's, driven by playwright-core; never a downloaded browser) with a fresh
// profile, the page's console errors, screenshots as artefacts.
//   SBCORLA_CLI        the sbcorla command (default build/bin/sbcorla)
//   SBCORLA_WEB_ROOT   the built page (default build/web)
//   SBCORLA_ARTIFACTS  where screenshots go (default build/test-artifacts/browser)
//   SBCORLA_CHROMIUM   the browser (default /usr/bin/chromium)
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import { mkdirSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { createRequire } from 'node:module';
import { after, before } from 'node:test';

export const repo = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const require = createRequire(path.join(repo, 'web', 'package.json'));
const { chromium } = require('playwright-core');

export const cli = process.env.SBCORLA_CLI || path.join(repo, 'build/bin/sbcorla');
export const webRoot = process.env.SBCORLA_WEB_ROOT || path.join(repo, 'build/web');
export const artifacts = process.env.SBCORLA_ARTIFACTS || path.join(repo, 'build/test-artifacts/browser');
export const example = (file) => path.join(repo, 'examples/dissertation', file);

// Starts `sbcorla serve` on a free port; resolves {url, stop()} once it listens. stop()
// sends SIGTERM and resolves the exit {code, signal}.
export function startServer(extraArgs = []) {
  const started = Date.now();
  const child = spawn(cli, ['serve', '--port', '0', '--web-root', webRoot, ...extraArgs], {
    stdio: ['ignore', 'pipe', 'pipe'],
  });
  let stderr = '';
  child.stderr.on('data', (d) => {
    stderr += `[${((Date.now() - started) / 1000).toFixed(2)} s] ${d}`;
  });
  const exited = new Promise((resolve) =>
    child.on('exit', (code, signal) => {
      stderr += `[${((Date.now() - started) / 1000).toFixed(2)} s] exited: ${code ?? signal}\n`;
      resolve({ code, signal, stderr });
    }),
  );
  return new Promise((resolve, reject) => {
    let stdout = '';
    const timer = setTimeout(() => reject(new Error(`sbcorla serve did not listen within 30 s: ${stderr}`)), 30000);
    child.on('error', (err) => {
      clearTimeout(timer);
      reject(err);
    });
    exited.then(({ code, signal }) => {
      clearTimeout(timer);
      reject(new Error(`sbcorla serve exited (${code ?? signal}) before listening: ${stderr}`));
    });
    child.stdout.on('data', (d) => {
      stdout += d;
      const m = stdout.match(/sbcorla serve: listening on (http:\/\/\S+)/);
      if (m) {
        clearTimeout(timer);
        resolve({
          url: m[1].replace(/\/$/, ''),
          stop: () => {
            stderr += `[${((Date.now() - started) / 1000).toFixed(2)} s] SIGTERM from the test\n`;
            child.kill('SIGTERM');
            return exited;
          },
          get stderr() {
            return stderr;
          },
        });
      }
    });
  });
}

// A headless Chromium with a fresh profile; resolves {context, page, errors, close()}.
// `errors` collects the page's console errors and uncaught exceptions.
export async function openBrowser(viewport = { width: 1400, height: 900 }) {
  const profile = mkdtempSync(path.join(tmpdir(), 'sbcorla-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.SBCORLA_CHROMIUM || '/usr/bin/chromium',
    headless: true,
    viewport,
    args: [
      '--headless',
      '--no-sandbox',
      '--disable-gpu',
      '--disable-quic',
      '--no-first-run',
      '--disable-background-networking',
      '--disable-component-update',
      '--disable-sync',
    ],
  });
  // Generous: on a loaded machine the server's compression of the bundle takes seconds.
  context.setDefaultNavigationTimeout(90000);
  context.setDefaultTimeout(60000);
  const page = context.pages()[0] ?? (await context.newPage());
  const errors = [];
  page.on('console', (msg) => {
    if (msg.type() === 'error') errors.push(`console: ${msg.text()} (${msg.location()?.url ?? ''})`);
  });
  page.on('pageerror', (err) => errors.push(`page: ${err.message}`));
  return {
    context,
    page,
    errors,
    close: async () => {
      await context.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}

export async function screenshot(page, name) {
  mkdirSync(artifacts, { recursive: true });
  const file = path.join(artifacts, `${name}.png`);
  await page.screenshot({ path: file });
  return file;
}

// JSON from the server (node's fetch).
export async function getJson(url) {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url}: ${response.status} ${await response.text()}`);
  return response.json();
}

export const text = (page, testid) => page.locator(`[data-testid=${testid}]`).first().textContent();

// Waits until the element's text satisfies `test` (a string or a RegExp).
export async function waitText(page, testid, test, timeout = 60000) {
  await page.waitForFunction(
    ([id, source, flags, exact]) => {
      const node = document.querySelector(`[data-testid=${id}]`);
      if (!node) return false;
      const value = node.textContent.trim();
      return exact !== null ? value === exact : new RegExp(source, flags).test(value);
    },
    typeof test === 'string' ? [testid, '', '', test] : [testid, test.source, test.flags, null],
    { timeout, polling: 100 },
  );
}

// The drawn counts a solution file should give (robots: the team's).
export function expectedCounts(solution, robots) {
  const robotOf = new Map(solution.nodes.map((n) => [n.id, n.robot]));
  const end = (id) => (id.startsWith('goal:') ? id.slice(5) : robotOf.get(id));
  const crossLinks = solution.edges.filter((e) => end(e.from) !== end(e.to)).length;
  return {
    robots,
    nodes: solution.nodes.length,
    links: solution.edges.length,
    crossLinks,
  };
}

// Runs a test's steps; when one fails, saves NAME-failure.png and adds the page's status
// lines and the server's standard error to the error.
export async function diagnosed(page, name, server, steps) {
  try {
    await steps();
  } catch (err) {
    await screenshot(page, `${name}-failure`).catch(() => {});
    const status = await page
      .evaluate(() =>
        [...document.querySelectorAll('[data-testid$=status], #health')].map(
          (e) => `${e.id || e.dataset.testid}: ${e.textContent}`,
        ),
      )
      .catch(() => []);
    err.message += `\n  page: ${status.join('\n        ')}\n  server stderr: ${server?.stderr ?? ''}`;
    throw err;
  }
}

// Registers the enclosing describe's hooks: before its tests a server of its own (started
// with the arguments `args()` gives) and a browser; after them the browser closed and the
// server stopped, which must exit 0. The returned object holds `server` and `browser`.
export function withServerAndBrowser({ viewport, args = () => [] } = {}) {
  const ctx = {};
  before(async () => {
    ctx.server = await startServer(await args());
    ctx.browser = await openBrowser(viewport);
  });
  after(async () => {
    await ctx.browser?.close();
    const exit = await ctx.server?.stop();
    assert.equal(exit?.code, 0, `sbcorla serve exited with ${exit?.code ?? exit?.signal}: ${exit?.stderr}`);
  });
  return ctx;
}
