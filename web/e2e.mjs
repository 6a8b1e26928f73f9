// End-to-end test of the web viewer in headless Chromium (Debian's package,
// driven by playwright-core; no browser is downloaded).
//
//   node web/e2e.mjs <site dir> <expectations.json> [screenshot.png]
//
// The expectations file (written by tests/browser.rs) maps a URL hash to the
// preset JSON that `hairmesh preset` resolves for the same look. Besides the
// viewer and embed.html it opens every documentation page under <site>/docs/.
// Exits non-zero when a check failed, printing what failed.
import { chromium } from "playwright-core";
import { PNG } from "pngjs";
import { spawn } from "node:child_process";
import { existsSync, readdirSync, readFileSync, writeFileSync } from "node:fs";
import { join } from "node:path";

const [site, expectationsPath, screenshotPath] = process.argv.slice(2);
const expectations = JSON.parse(readFileSync(expectationsPath, "utf8"));
const READY_TIMEOUT = 600_000; // software WebGPU (SwiftShader) on 2 cores is slow
const port = 20000 + Math.floor(Math.random() * 20000);
// The server web/serve.sh runs (it sends .gz copies where a release build made them).
const server = spawn("python3", [new URL("serve.py", import.meta.url).pathname, String(port), site], { stdio: "ignore" });
const base = `http://127.0.0.1:${port}`;
let failures = 0;
let passes = 0;
const testStart = Date.now();

// Each line carries the seconds since the run began, so that a slow run
// shows where its time went.
function check(condition, message) {
  const at = `[${((Date.now() - testStart) / 1000).toFixed(0).padStart(4)} s]`;
  if (condition) {
    passes++;
    console.log(`ok   ${at} ${message}`);
  } else {
    failures++;
    console.log(`FAIL ${at} ${message}`);
  }
}

async function waitForServer() {
  for (let i = 0; i < 100; i++) {
    try { await fetch(base + "/index.html"); return; } catch { await new Promise((r) => setTimeout(r, 100)); }
  }
  throw new Error("the static server did not start");
}

async function waitReady(frameOrPage, label) {
  const start = Date.now();
  await frameOrPage.waitForSelector("canvas[data-state=ready], canvas[data-state=error]", { timeout: READY_TIMEOUT });
  const state = await frameOrPage.getAttribute("canvas", "data-state");
  const seconds = ((Date.now() - start) / 1000).toFixed(1);
  const message = state === "error" ? await frameOrPage.textContent("#status") : "";
  check(state === "ready", `${label} reaches ready (${seconds} s)${message ? ": " + message : ""}`);
  return state === "ready";
}

// Playwright's screenshot waits for the page's next frame; SwiftShader on two
// busy cores can take tens of seconds to draw one (an animated crowd most of
// all), so wait longer than its 30 s default. A screenshot that still does not
// come back is a failed check (when it measures something) or a skipped
// artifact, never a crash of the whole run.
const SCREENSHOT_TIMEOUT = 240_000;
async function screenshot(page, label) {
  try {
    return await page.screenshot({ timeout: SCREENSHOT_TIMEOUT });
  } catch (error) {
    console.log(`  no screenshot of ${label}: ${error.message.split("\n")[0]}`);
    return null;
  }
}
async function saveArtifact(page, label, path) {
  if (!path) return;
  const shot = await screenshot(page, label);
  if (shot) writeFileSync(path, shot);
}

// Brown hair (and skin): clearly redder than blue, unlike the grey backdrop
// and the overlay.
const isHair = (data, i) => data[i] > data[i + 2] + 18 && data[i] > 35;

// The fraction of a screenshot's pixels (or of those in the box [x, y, w, h])
// that are hair.
function hairPixelFraction(png, box) {
  if (!png) return 0;
  const image = PNG.sync.read(png);
  const [x0, y0, w, h] = box ?? [0, 0, image.width, image.height];
  let hair = 0, all = 0;
  for (let y = Math.max(0, Math.floor(y0)); y < Math.min(image.height, y0 + h); y++) {
    for (let x = Math.max(0, Math.floor(x0)); x < Math.min(image.width, x0 + w); x++) {
      all++;
      if (isHair(image.data, (y * image.width + x) * 4)) hair++;
    }
  }
  return hair / Math.max(all, 1);
}

// The mean x of a screenshot's hair pixels, and the share of them inside
// the box [x, y, w, h].
function hairPlacement(png, [bx, by, bw, bh]) {
  const image = PNG.sync.read(png);
  let count = 0, sumX = 0, inside = 0;
  for (let y = 0; y < image.height; y++) {
    for (let x = 0; x < image.width; x++) {
      if (!isHair(image.data, (y * image.width + x) * 4)) continue;
      count++;
      sumX += x;
      if (x >= bx && x < bx + bw && y >= by && y < by + bh) inside++;
    }
  }
  return { meanX: sumX / Math.max(count, 1), insideShare: inside / Math.max(count, 1) };
}

// The mean difference (0-255) of two screenshots over the pixels that are
// hair in either: the overlay's changing figures are not hair.
function hairDifference(a, b) {
  if (!a || !b) return 0;
  const [x, y] = [PNG.sync.read(a), PNG.sync.read(b)];
  if (x.width !== y.width || x.height !== y.height) return 0;
  let sum = 0, count = 0;
  for (let i = 0; i < x.data.length; i += 4) {
    if (!isHair(x.data, i) && !isHair(y.data, i)) continue;
    count++;
    for (let k = 0; k < 3; k++) sum += Math.abs(x.data[i + k] - y.data[i + k]);
  }
  return sum / Math.max(3 * count, 1);
}

// Order-independent deep equality of two JSON values.
const canonical = (value) =>
  Array.isArray(value) ? value.map(canonical)
    : value && typeof value === "object"
      ? Object.fromEntries(Object.keys(value).sort().map((k) => [k, canonical(value[k])]))
      : value;
const sameJson = (a, b) => JSON.stringify(canonical(a)) === JSON.stringify(canonical(b));

// Opens `url` as a new document. Going from one hash of a page to another
// is a same-document navigation: the old viewer would start drawing the
// new look (work SwiftShader cannot drop) before a reload replaced it.
async function openFresh(page, url) {
  await page.goto("about:blank");
  await page.goto(url);
}

await waitForServer();
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium",
  headless: false, // the flags below select the new headless mode explicitly
  args: [
    "--headless=new", "--no-sandbox", "--enable-unsafe-webgpu", "--enable-features=Vulkan",
    "--use-vulkan=swiftshader", "--use-angle=vulkan", "--disable-background-networking",
    "--disable-component-update", "--disable-sync", "--no-first-run",
  ],
});
try {
  // 800x600: the page a reader without a GPU opens first (and the frames
  // SwiftShader draws cheapest).
  const context = await browser.newContext({ viewport: { width: 800, height: 600 } });
  // A navigation waits for the page before to unload and for the new one's
  // module to load; behind a frame SwiftShader is still drawing that takes
  // longer than playwright's 30 s (a clean CI run timed out reloading).
  context.setDefaultNavigationTimeout(READY_TIMEOUT);
  const page = await context.newPage();
  page.on("console", (m) => { if (m.type() === "error") console.log(`  console: ${m.text()}`); });

  // 1. The default look: hair within 30 s on this software adapter (a
  // preview, fewer strands), beside the overlay, then the full frame once
  // the view rests; the resolved preset.
  const defaultStart = Date.now();
  await page.goto(`${base}/index.html`);
  if (await waitReady(page, "index.html")) {
    const readySeconds = (Date.now() - defaultStart) / 1000;
    const stats = await page.evaluate(() => window.hairmesh.stats());
    const preview = stats.finished ?? {};
    // The goal is hair within 30 s on software WebGPU on 2 cores; a
    // wall-clock figure on a shared machine is a measurement, printed, not
    // a check (a clean CI run here took 37 s, a warm one 20 s). The check
    // is that a preview comes first, within a bound that only a real
    // regression crosses.
    check(readySeconds < 120 && preview.detail === "preview",
      `the default page shows hair first as a ${preview.detail} of ${preview.strands} strands, ${preview.vertices} vertices, in ${readySeconds.toFixed(1)} s (goal: under 30 s; checked: under 120 s)`);
    const previewShot = await screenshot(page, "the preview");
    if (previewShot && stats.overlay) {
      const { meanX, insideShare } = hairPlacement(previewShot, stats.overlay);
      const [ox, , ow] = stats.overlay;
      check(meanX > ox + ow && insideShare < 0.05,
        `the character is framed beside the overlay (hair's mean x ${meanX.toFixed(0)} px, the overlay ends at ${(ox + ow).toFixed(0)}; ${(100 * insideShare).toFixed(1)}% under it)`);
    } else {
      check(false, `a screenshot and the overlay's box (${JSON.stringify(stats.overlay)})`);
    }
    const full = await page.waitForFunction(() => window.hairmesh.stats().finished?.detail === "full", null, { timeout: READY_TIMEOUT })
      .then(() => page.evaluate(() => window.hairmesh.stats().finished), () => null);
    check(full && full.vertices > preview.vertices,
      `the full frame follows at rest, ${((Date.now() - defaultStart) / 1000).toFixed(1)} s after the page opened: ${full?.strands} strands, ${full?.vertices} vertices in ${(full?.ms / 1000).toFixed(1)} s`);
    const shot = await screenshot(page, "the default look");
    const fraction = hairPixelFraction(shot);
    check(fraction > 0.02, `hair pixels on the canvas (${(fraction * 100).toFixed(1)}% of the page)`);
    if (screenshotPath && shot) writeFileSync(screenshotPath, shot);
    const preset = await page.evaluate(() => window.hairmesh.preset());
    check(sameJson(preset, expectations[""]), "window.hairmesh.preset() is the default preset");
  }

  // 2. Every hash reproduces the look `hairmesh preset` resolves for it.
  for (const [hash, expected] of Object.entries(expectations)) {
    if (hash === "") continue;
    await openFresh(page, `${base}/index.html#${hash}`);
    if (await waitReady(page, `#${hash}`)) {
      const preset = await page.evaluate(() => window.hairmesh.preset());
      check(sameJson(preset, expected), `#${hash} reproduces its look`);
      if (!sameJson(preset, expected)) console.log(JSON.stringify(preset), "\nvs\n", JSON.stringify(expected));
      const notice = await page.getAttribute("canvas", "data-notice");
      if (hash.includes("garbled")) check(notice && notice.length > 0, `#${hash} shows a notice: ${notice}`);
    }
  }

  // 3. The last look survives a new visit without a hash (local storage).
  const last = Object.keys(expectations).filter((h) => h !== "").at(-1);
  await openFresh(page, `${base}/index.html`);
  if (await waitReady(page, "index.html after a reload")) {
    const preset = await page.evaluate(() => window.hairmesh.preset());
    check(sameJson(preset, expectations[last]), "the last look survived the reload");
    // 4. A bad preset file is refused with a notice; the look stays.
    await page.evaluate(() => window.hairmesh.load("{ not json"));
    await page.waitForFunction(() => document.querySelector("canvas").dataset.notice, null, { timeout: 60_000 });
    const after = await page.evaluate(() => window.hairmesh.preset());
    check(sameJson(after, preset), "a malformed preset file leaves the look as it was");
    const notice = await page.getAttribute("canvas", "data-notice");
    check(/preset not loaded/.test(notice ?? ""), `the bad file gets a one-line notice: ${notice}`);

    // 4b. A lost GPU device (destroyed on purpose, as a driver reset would
    // lose it): a notice, then the same look on a new device.
    await page.evaluate(() => window.hairmesh.loseDevice());
    // The lost state may pass before a poll sees it: the notice stays.
    await page.waitForFunction(() => {
      const canvas = document.querySelector("canvas");
      return canvas?.dataset.state === "lost" || /device was lost/.test(canvas?.dataset.notice ?? "");
    }, null, { timeout: 30_000, polling: 100 }).catch(() => {});
    const lostText = await page.textContent("#status");
    check(/device was lost/.test(lostText ?? ""), `a lost device shows a notice: ${lostText}`);
    await page.waitForFunction(
      () => document.querySelector("canvas").dataset.state !== "lost", null, { timeout: READY_TIMEOUT },
    ).catch(() => {});
    if (await waitReady(page, "the viewer after a lost device")) {
      const restored = await page.evaluate(() => window.hairmesh.preset());
      check(sameJson(restored, preset), "the look came back on the new device");
      const restoredNotice = await page.getAttribute("canvas", "data-notice");
      check(/device was lost/.test(restoredNotice ?? ""), `data-notice says what happened: ${restoredNotice}`);
      await page.waitForTimeout(1000);
      const fraction = hairPixelFraction(await screenshot(page, "the restored viewer"));
      check(fraction > 0.02, `hair on the canvas again (${(fraction * 100).toFixed(1)}% of the page)`);
    }
  }

  // 5a. Files dropped on the page: a hair mesh (OBJ) becomes the look's
  // hair mesh; a groom (.hair, .usda) is drawn as it is; a broken file
  // changes nothing and says so. Then the downloads, from the look.
  const drop = (name) => page.evaluate(async (name) => {
    const bytes = await (await fetch(`test-files/${name}`)).arrayBuffer();
    const transfer = new DataTransfer();
    transfer.items.add(new File([bytes], name));
    document.dispatchEvent(new DragEvent("drop", { dataTransfer: transfer, bubbles: true, cancelable: true }));
  }, name);
  const notice = () => page.getAttribute("canvas", "data-notice");
  const waitFor = (fn, arg) => page.waitForFunction(fn, arg, { timeout: READY_TIMEOUT }).then(() => true, () => false);
  await openFresh(page, `${base}/index.html#preset=wavy&strands.count=4000`);
  if (await waitReady(page, "the viewer before drops")) {
    await drop("bob.obj");
    const meshLoaded = await waitFor(() => window.hairmesh.preset().hair_mesh === "bob.obj");
    check(meshLoaded && /hair mesh bob.obj loaded/.test(await notice()), `a dropped OBJ is the hair mesh: ${await notice()}`);
    await page.waitForTimeout(1500);
    const meshFraction = hairPixelFraction(await screenshot(page, "the dropped hair mesh"));
    check(meshFraction > 0.02, `hair grows from the dropped hair mesh (${(meshFraction * 100).toFixed(1)}% of the page)`);
    for (const [name, kind] of [["look.hair", "cyHair"], ["look.usda", "USD"]]) {
      await drop(name);
      const shown = await waitFor((name) => window.hairmesh.stats().groom === name, name);
      const text = await notice();
      check(shown && text.includes(`${kind} groom: 3000 strands`), `a dropped ${name} is drawn as a groom: ${text}`);
    }
    await page.waitForTimeout(1500);
    const groomShot = await screenshot(page, "the dropped groom");
    const groomFraction = hairPixelFraction(groomShot);
    check(groomFraction > 0.02, `the groom is on the canvas (${(groomFraction * 100).toFixed(1)}% of the page)`);
    if (screenshotPath && groomShot) writeFileSync(screenshotPath.replace(/\.png$/, "-groom.png"), groomShot);
    await drop("broken.hair");
    const refused = await waitFor(() => /broken\.hair not loaded/.test(document.querySelector("canvas").dataset.notice ?? ""));
    const still = await page.evaluate(() => window.hairmesh.stats().groom);
    check(refused && still === "look.usda", `a broken groom is refused and the groom stays (${still}): ${await notice()}`);

    // "Fit hair mesh" on the groom shown: the fitted look is generated, its
    // sliders live, its link short.
    await page.evaluate(() => window.hairmesh.fit());
    const fitted = await waitFor(() => window.hairmesh.preset().hair_mesh === "look-fit.obj");
    const fitNotice = await notice();
    const fitError = Number(/error ([0-9.]+)% of the diagonal/.exec(fitNotice ?? "")?.[1]);
    check(fitted && fitError < 3, `the groom is fitted (${fitError}% of the diagonal): ${fitNotice}`);
    if (fitted) {
      const edited = await page.evaluate(() => {
        const preset = window.hairmesh.preset();
        preset.curl.rotations += 1;
        window.hairmesh.load(JSON.stringify(preset));
        return preset.curl.rotations;
      });
      const live = await waitFor((r) => window.hairmesh.preset().curl.rotations === r && !window.hairmesh.stats().groom, edited);
      const hash = await page.evaluate(() => location.hash);
      check(live && hash.includes("hair_mesh=look-fit.obj") && hash.length < 400, `the fitted look takes edits, its link is short (${hash.length} characters)`);
      await page.waitForTimeout(1500);
      const fitShot = await screenshot(page, "the fitted look");
      const fitFraction = hairPixelFraction(fitShot);
      check(fitFraction > 0.02, `the fitted look is on the canvas (${(fitFraction * 100).toFixed(1)}% of the page)`);
      if (screenshotPath && fitShot) writeFileSync(screenshotPath.replace(/\.png$/, "-fit.png"), fitShot);
    }

    // Back to the look (a preset), then every download.
    await page.evaluate(() => {
      const preset = window.hairmesh.preset();
      preset.strands.count = 4000;
      preset.strands.segments = 32;
      window.hairmesh.load(JSON.stringify(preset));
    });
    await waitFor(() => !window.hairmesh.stats().groom);
    const download = async (kind) => {
      const [file] = await Promise.all([
        page.waitForEvent("download", { timeout: READY_TIMEOUT }),
        page.evaluate((kind) => window.hairmesh.download(kind), kind),
      ]);
      return { name: file.suggestedFilename(), bytes: readFileSync(await file.path()) };
    };
    const usda = await download("usda");
    const counts = /curveVertexCounts = \[([^\]]*)\]/.exec(usda.bytes.toString("utf8"))?.[1].split(",").length;
    check(usda.name.endsWith(".usda") && usda.bytes.toString("utf8").startsWith("#usda 1.0") && counts === 4000,
      `Download strands .usda: ${usda.name}, ${counts} curves`);
    // tests/browser.rs reads it with Pixar's usd-core.
    if (screenshotPath) writeFileSync(screenshotPath.replace(/[^/]*$/, "downloaded.usda"), usda.bytes);
    const hair = await download("hair");
    check(hair.bytes.subarray(0, 4).toString() === "HAIR" && hair.bytes.readUInt32LE(4) === 4000,
      `Download strands .hair: ${hair.name}, ${hair.bytes.length} bytes, ${hair.bytes.readUInt32LE(4)} strands`);
    const obj = await download("obj");
    check(obj.name.endsWith(".obj") && obj.bytes.toString("utf8").includes("o layer_00"), `Download hair mesh .obj: ${obj.name}`);
    const meshJson = JSON.parse((await download("mesh-json")).bytes.toString("utf8"));
    check(meshJson.format === "hairmesh/hair-mesh" && meshJson.layers.length >= 3, `Download hair mesh .json: ${meshJson.layers.length} layers`);
  }

  // 5. A crowd from the URL: one dispatch and a few draws for every
  // character, LOD on, and play simulating the walk: its clock advances,
  // the hair moves between frames; a lost device restarts the simulation.
  await openFresh(page, `${base}/index.html#preset=wavy&strands.count=300&scene=crowd&characters=12&animate=1&motion=walk`);
  if (await waitReady(page, "crowd")) {
    const first = await page.evaluate(() => window.hairmesh.stats());
    const shotBefore = await screenshot(page, "the crowd walking");
    const simTime = (stats) => stats?.simulation?.time ?? 0;
    // SwiftShader draws a frame every few seconds here: wait for the next
    // ones, until the walk has moved on a tenth of a second.
    const t0 = simTime(await page.evaluate(() => window.hairmesh.stats()));
    await page.waitForFunction((t) => (window.hairmesh.stats().simulation?.time ?? 0) > t + 0.1, t0, { timeout: 180_000 }).catch(() => {});
    const later = await page.evaluate(() => window.hairmesh.stats());
    const shotAfter = await screenshot(page, "the crowd walking, later");
    check(first.characters === 12, `the crowd has 12 characters (${first.characters})`);
    // Under the studio rig five passes draw hair (light depth and deep
    // opacity for the key and for the rim, then the camera), three the
    // heads (the key's and the rim's head shadow, the camera), once for
    // each of the busts' four levels of detail in the frame.
    check(first.dispatches === 1 && first.draws_per_pass >= 1 && first.draws_per_pass <= 8
      && first.hair_draws === 5 * first.draws_per_pass
      && first.head_draws % 3 === 0 && first.head_draws >= 3 && first.head_draws <= 3 * 4,
      `the crowd is one dispatch, ${first.hair_draws} hair draws and ${first.head_draws} head draws`);
    check(later.simulation?.motion === "walk" && simTime(later) > t0,
      `play simulates the walk (t = ${t0.toFixed(3)} s, then ${simTime(later).toFixed(3)} s; ${later.simulation?.ms?.toFixed(1)} ms a frame)`);
    check(later.simulation?.engine === "gpu",
      `on WebGPU the compute shader steps the crowd (engine: ${later.simulation?.engine})`);
    const moved = hairDifference(shotBefore, shotAfter);
    check(moved > 1, `the hair moves between frames (hair pixels ${moved.toFixed(1)}/255 apart)`);
    await saveArtifact(page, "the crowd", screenshotPath?.replace(/\.png$/, "-crowd.png"));
    // A lost device: the same crowd on a new device, its walk from rest.
    const beforeLoss = simTime(await page.evaluate(() => window.hairmesh.stats()));
    await page.evaluate(() => window.hairmesh.loseDevice());
    await page.waitForFunction(() => {
      const canvas = document.querySelector("canvas");
      return canvas?.dataset.state === "lost" || /device was lost/.test(canvas?.dataset.notice ?? "");
    }, null, { timeout: 30_000, polling: 100 }).catch(() => {});
    await page.waitForFunction(
      () => document.querySelector("canvas").dataset.state !== "lost", null, { timeout: READY_TIMEOUT },
    ).catch(() => {});
    if (await waitReady(page, "the walking crowd after a lost device")) {
      const restarted = await page.evaluate(() => window.hairmesh.stats());
      check(restarted.characters === 12 && restarted.simulation?.motion === "walk" && simTime(restarted) < beforeLoss,
        `the simulation restarts on the new device (t = ${beforeLoss.toFixed(3)} s before, ${simTime(restarted).toFixed(3)} s after)`);
    }
    // The dynamics' cost in this browser's wasm (one thread), as the motion
    // page's "measure" button reports it: printed for the docs, checked
    // only for being a measurement of the crowd asked for.
    for (const characters of [1, 10, 100]) {
      const result = await page.evaluate((n) => window.hairmesh.simulationBenchmark(n, 20), characters);
      const ms = result?.step_ms?.median;
      check(result?.characters === characters && result.particles >= 100 * characters && ms > 0 && Number.isFinite(ms),
        `the wasm simulation of ${characters} walking: ${result?.particles} particles, ${ms?.toFixed(2)} ms a 60 Hz step (median of ${result?.steps}; p10 ${result?.step_ms?.p10?.toFixed(2)}, p90 ${result?.step_ms?.p90?.toFixed(2)})`);
    }
  }

  // 6. The embedding example: three <hairmesh-viewer> elements on one
  // module and one device, events and methods, and an iframe.
  // A page tall enough for its three elements to be on screen together.
  await page.setViewportSize({ width: 1100, height: 760 });
  await page.goto(`${base}/embed.html`);
  const elements = await page.$$eval("hairmesh-viewer", (list) => list.map((e) => e.id));
  check(elements.length === 3, `embed.html holds three elements (${elements.join(", ")})`);
  const readyEvents = await page.evaluate(() => {
    window.__ready = [];
    window.__changes = [];
    for (const viewer of document.querySelectorAll("hairmesh-viewer")) {
      if (viewer.dataset.state === "ready") window.__ready.push(viewer.id);
      viewer.addEventListener("ready", () => window.__ready.push(viewer.id));
      viewer.addEventListener("change", (event) => window.__changes.push([viewer.id, event.detail.preset.curl.rotations]));
    }
  });
  for (const id of elements) {
    const start = Date.now();
    const ready = await page.waitForSelector(`hairmesh-viewer#${id}[data-state=ready]`, { timeout: READY_TIMEOUT }).then(() => true, () => false);
    check(ready, `element #${id} reaches ready (${((Date.now() - start) / 1000).toFixed(1)} s)`);
  }
  const shared = await page.evaluate(async () => {
    const wasmFetches = performance.getEntriesByType("resource").filter((r) => r.name.endsWith("hairmesh_bg.wasm")).length;
    const { devicesCreated } = await import("./hairmesh-embed.js");
    return { wasmFetches, devices: await devicesCreated(), ready: window.__ready.length };
  });
  // The iframe (loading="lazy", below the fold) has not fetched its own yet.
  check(shared.wasmFetches === 1 && shared.devices === 1,
    `the elements share one wasm module (${shared.wasmFetches} fetched) and one device (${shared.devices} created)`);
  const elementPresets = await page.evaluate(() => [...document.querySelectorAll("hairmesh-viewer")].map((e) => e.preset()));
  check(sameJson(elementPresets[1], expectations["preset=curly&curl.rotations=5&strands.count=10000"]) && elementPresets[0].hair_mesh === "long" && elementPresets[2].curl.rotations === 14,
    "each element shows the look of its attributes (curly's is the CLI's for the same keys)");
  // Every element's box holds hair: the screenshot is taken while their
  // previews are on screen (after load() below it would wait behind every
  // element's full frame and coily's new one).
  const shots = await screenshot(page, "embed.html elements");
  if (shots) {
    const boxes = await page.$$eval("hairmesh-viewer", (list) => list.map((e) => { const r = e.getBoundingClientRect(); return [r.x, r.y, r.width, r.height]; }));
    const fractions = boxes.map((box) => hairPixelFraction(shots, box));
    check(fractions.every((f) => f > 0.02), `every element draws hair (${fractions.map((f) => (100 * f).toFixed(1) + "%").join(", ")} of its box)`);
  }
  // load() with a changed preset: the element takes it and says so.
  await page.evaluate(() => document.getElementById("more-turns").click());
  const changed = await page.waitForFunction(() => window.__changes.some(([id, r]) => id === "coily" && r === 16), null, { timeout: READY_TIMEOUT }).then(() => true, () => false);
  const coily = await page.evaluate(() => document.getElementById("coily").preset().curl.rotations);
  check(changed && coily === 16, `load() changes one element and fires change (curl.rotations ${coily})`);
  // Scrolling waits for two steady frames of the page; with the elements'
  // full frames in SwiftShader's queue those can take tens of seconds.
  await page.locator("#curly-frame").scrollIntoViewIfNeeded({ timeout: SCREENSHOT_TIMEOUT })
    .catch((error) => console.log(`  could not scroll to the iframe: ${error.message.split("\n")[0]}`));
  {
    const start = Date.now();
    const canvas = page.frameLocator("#curly-frame").locator("canvas[data-state=ready]");
    await canvas.waitFor({ timeout: READY_TIMEOUT }).catch(() => {});
    const ready = (await canvas.count()) === 1;
    check(ready, `the iframe viewer reaches ready (${((Date.now() - start) / 1000).toFixed(1)} s)`);
  }
  await saveArtifact(page, "embed.html", screenshotPath?.replace(/\.png$/, "-embed.png"));

  // 6b. The documentation pages (web/docs/, which web/build.sh copies to
  // the site's docs/), one page at a time: each <hairmesh-viewer> on a page
  // reaches ready with its look applied (no "link:" notice of a pair that
  // was skipped), every relative href and src (and a viewer's preset file)
  // answers 200 and every #fragment names an id of its page, the contents
  // page links every page, and no page logs a console error.
  await page.goto("about:blank"); // embed.html's viewers and device go
  const docsDir = join(site, "docs");
  const docsPages = existsSync(docsDir) ? readdirSync(docsDir).filter((n) => n.endsWith(".html")).sort() : [];
  check(docsPages.includes("index.html"), `the site has documentation pages (${docsPages.length} under /docs/)`);
  const docsStart = Date.now();
  const fetched = new Map(); // URL without its fragment -> { status, text }
  const fetchOnce = (url) => {
    if (!fetched.has(url)) {
      fetched.set(url, fetch(url).then(
        async (r) => ({ status: r.status, text: /html/.test(r.headers.get("content-type") ?? "") ? await r.text() : "" }),
        (error) => ({ status: error.message, text: "" })));
    }
    return fetched.get(url);
  };
  let contentsLinks = [];
  for (const name of docsPages) {
    const docs = await context.newPage();
    const errors = [];
    docs.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
    docs.on("pageerror", (error) => errors.push(error.message));
    const url = `${base}/docs/${name}`;
    const start = Date.now();
    const response = await docs.goto(url);
    check(response?.status() === 200, `docs/${name} is served (${response?.status()})`);
    // The viewers start one after another. Every one must start with its
    // look applied: its first pass has set data-notice, with no "link:"
    // notice of a pair that was skipped. On the contents page the first
    // one must also draw (every page embeds with the same script, and
    // section 6 checks embed.html's elements' pixels). Waiting for every
    // viewer's first frame took 4 of the test's minutes on SwiftShader,
    // each page's frames queueing on one device.
    const mustDraw = (i) => i === 0 && name === "index.html";
    const viewers = docs.locator("hairmesh-viewer");
    const count = await viewers.count();
    const problems = [];
    for (let i = 0; i < count; i++) {
      if (mustDraw(i)) await viewers.nth(i).scrollIntoViewIfNeeded().catch(() => {});
      await docs.waitForFunction(([i, draw]) => {
        const viewer = document.querySelectorAll("hairmesh-viewer")[i];
        const state = viewer.dataset.state ?? "";
        const started = viewer.querySelector("canvas")?.hasAttribute("data-notice");
        return state === "error" || state === "ready" || (!draw && started);
      }, [i, mustDraw(i)], { timeout: READY_TIMEOUT, polling: 250 }).catch(() => {});
      // The page's thread may be busy for long with the next viewer
      // starting: over playwright's default 30 s on a loaded machine.
      const viewer = await viewers.nth(i).evaluate((v) => ({
        state: v.dataset.state ?? "loading",
        notice: v.querySelector("canvas")?.dataset.notice,
        message: v.querySelector(".hairmesh-status")?.textContent ?? "",
        attributes: ["preset", "scene", "look"].map((a) => v.hasAttribute(a) ? `${a}="${v.getAttribute(a)}"` : "").join(" ").trim(),
      }), undefined, { timeout: READY_TIMEOUT });
      if (viewer.state === "error" || (mustDraw(i) && viewer.state !== "ready")) problems.push(`${viewer.attributes}: ${viewer.state} ${viewer.message}`);
      else if (viewer.notice === undefined) problems.push(`${viewer.attributes}: never started`);
      else if (viewer.notice.startsWith("link")) problems.push(`${viewer.attributes}: ${viewer.notice}`);
    }
    const seconds = ((Date.now() - start) / 1000).toFixed(1);
    check(problems.length === 0, `docs/${name}: ${count} viewer${count === 1 ? "" : "s"} started with its look${count > 0 && mustDraw(0) ? ", the first one drawing" : ""} (${seconds} s)${problems.map((p) => "\n       " + p).join("")}`);
    // Links, as written in the page (not as the browser resolved them).
    const links = await docs.evaluate(() => [
      ...[...document.querySelectorAll("[href]")].map((e) => e.getAttribute("href")),
      ...[...document.querySelectorAll("[src]")].map((e) => e.getAttribute("src")),
      ...[...document.querySelectorAll("hairmesh-viewer[preset$='.json']")].map((e) => e.getAttribute("preset")),
    ]);
    const relative = links.filter((link) => !/^[a-z][a-z0-9+.-]*:/i.test(link));
    if (name === "index.html") contentsLinks = relative;
    const broken = [];
    for (const link of relative) {
      const target = new URL(link, url);
      const { status, text } = await fetchOnce(target.href.replace(/#.*$/, ""));
      if (status !== 200) broken.push(`${link} (${status})`);
      else if (target.hash && target.pathname.startsWith("/docs/") && !text.includes(`id="${decodeURIComponent(target.hash.slice(1))}"`)) broken.push(`${link} (no such id)`);
    }
    check(broken.length === 0, `docs/${name}: its ${relative.length} relative links answer 200${broken.length ? ": " + broken.join(", ") : ""}`);
    check(errors.length === 0, `docs/${name}: no console error${errors.map((e) => "\n       " + e).join("")}`);
    await docs.close();
  }
  const unlinked = docsPages.filter((n) => n !== "index.html" && !contentsLinks.some((l) => l.replace(/#.*$/, "") === n));
  check(unlinked.length === 0, `docs/index.html links every page${unlinked.length ? ", not " + unlinked.join(", ") : ""} (docs checked in ${((Date.now() - docsStart) / 1000).toFixed(1)} s)`);
} finally {
  await browser.close();
}

// 7. Without WebGPU the viewer runs on the WebGL2 fallback: the default
// look and a crowd reach ready with hair on the canvas, the same presets.
const plain = await chromium.launch({
  executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium",
  headless: false,
  args: ["--headless=new", "--no-sandbox", "--disable-features=WebGPU", "--no-first-run", "--disable-sync"],
});
try {
  for (const [hash, label] of [["", "the default look"], ["preset=wavy&strands.count=300&scene=crowd&characters=12", "a crowd"]]) {
    // A page of its own each: a changed hash alone does not restart the viewer.
    const page = await plain.newPage({ viewport: { width: 900, height: 640 } });
    page.setDefaultNavigationTimeout(READY_TIMEOUT);
    await page.goto(`${base}/index.html#${hash}`);
    if (hash === "") {
      // With WebGPU disabled Chromium may still expose navigator.gpu, but it
      // gives no adapter: the viewer's "no adapter" path to the fallback.
      const adapter = await page.evaluate(async () => Boolean(navigator.gpu && await navigator.gpu.requestAdapter()));
      check(!adapter, "this browser gives no WebGPU adapter");
    }
    const ready = await waitReady(page, `without WebGPU, ${label}`);
    if (!ready) continue;
    const backend = await page.getAttribute("canvas", "data-backend");
    const { preset, stats } = await page.evaluate(() => ({ preset: window.hairmesh.preset(), stats: window.hairmesh.stats() }));
    check(backend === "webgl2" && stats.fallback === true, `${label} runs on WebGL2 (${backend}, fallback ${stats.fallback})`);
    if (hash === "") {
      check(sameJson(preset, expectations[""]), "the fallback's preset JSON is the CLI's default preset");
    } else {
      check(preset.strands.count === 300 && stats.characters === 12 && stats.strands === 12 * 300,
        `the fallback's crowd: 12 characters of 300 strands (${stats.characters}, ${stats.strands} strands)`);
    }
    const shot = await screenshot(page, `the fallback, ${label}`);
    const fraction = hairPixelFraction(shot);
    check(fraction > 0.02, `the fallback draws hair for ${label} (${(100 * fraction).toFixed(1)}% of the canvas)`);
    if (shot && screenshotPath) writeFileSync(screenshotPath.replace(/\.png$/, hash ? "-fallback-crowd.png" : "-fallback.png"), shot);
    await page.close();
  }
} finally {
  await plain.close();
  server.kill();
}
console.log(`${passes} passed, ${failures} failed`);
process.exit(failures === 0 ? 0 : 1);
