// hairmesh-embed.js: live hairmesh viewers in any page, one script tag.
//
//   <script type="module" src="https://example.org/hairmesh/hairmesh-embed.js"></script>
//   <hairmesh-viewer preset="curly" look="curl.rotations=5&strands.count=20000"></hairmesh-viewer>
//
// Attributes (read when the element is connected):
//   preset    a built-in preset name (`hairmesh presets`), or the URL of a preset JSON file
//   look      URL-hash-style `key=value` pairs over it, as the viewer's links have them
//   scene     `single` (the default) or `crowd`, e.g. scene="crowd" look="characters=12"
//   controls  present: the viewer's full overlay; absent: the canvas and an "open in viewer" link
// Events:  `ready` (detail.preset) once the first frame is drawn, `change`
//          (detail.preset, detail.hash) on every edit or load, `error` (detail.message).
// Methods: `load(preset)` (an object or JSON text; a bad one leaves the look and
//          shows a notice), `preset()` (the current preset object, or null before ready).
//
// Every element of a page runs in one instance of the wasm module (fetched
// once, next to this file) and draws with one WebGPU device: the viewers
// start one after another, and the first creates the device the others share.
// Without WebGPU each draws with its own WebGL2 context (the fallback).

const base = new URL(".", import.meta.url);
const viewerUrl = new URL("index.html", base).href;

let modulePromise = null;
/** The page's one instance of the wasm module. */
function wasmModule() {
  modulePromise ??= import(new URL("pkg/hairmesh.js", base).href).then(async (module) => {
    await module.default();
    return module;
  });
  return modulePromise;
}

// Viewers start one at a time (see above).
let starting = Promise.resolve();

const style = `
hairmesh-viewer { display: block; position: relative; aspect-ratio: 1; min-height: 120px;
                  background: #101113; color: #ddd; border-radius: 8px; overflow: hidden; }
hairmesh-viewer > canvas { position: absolute; inset: 0; width: 100%; height: 100%; display: block;
                           touch-action: none; outline: none; }
hairmesh-viewer > .hairmesh-status { position: absolute; inset: 0; display: flex; align-items: center;
                  justify-content: center; text-align: center; padding: 1em;
                  font: 14px/1.4 system-ui, sans-serif; pointer-events: none; }
hairmesh-viewer > .hairmesh-status.error { color: #ff9b8a; }
hairmesh-viewer > .hairmesh-status.hidden { display: none; }
`;

function addStyle() {
  if (document.getElementById("hairmesh-embed-style")) return;
  const element = document.createElement("style");
  element.id = "hairmesh-embed-style";
  element.textContent = style;
  document.head.append(element);
}

/** The element's attributes as the URL hash the viewer reads. */
function lookHash(element, presetName) {
  const pairs = [];
  if (presetName) pairs.push(`preset=${encodeURIComponent(presetName)}`);
  const scene = element.getAttribute("scene");
  if (scene) pairs.push(`scene=${encodeURIComponent(scene)}`);
  const look = (element.getAttribute("look") ?? "").replace(/^#/, "");
  if (look) pairs.push(look);
  if (!element.hasAttribute("controls")) pairs.push("embed=1");
  return pairs.join("&");
}

class HairmeshViewer extends HTMLElement {
  #id = null;
  #module = null;
  #ready = false;
  #status = null;

  connectedCallback() {
    if (this.#status) return; // moved in the document: it keeps running
    addStyle();
    const canvas = document.createElement("canvas");
    canvas.dataset.state = "loading";
    this.#status = document.createElement("div");
    this.#status.className = "hairmesh-status";
    this.#status.setAttribute("role", "status");
    this.#status.textContent = "Loading hairmesh…";
    this.append(canvas, this.#status);
    this.addEventListener("dragover", (event) => event.preventDefault());
    this.addEventListener("drop", async (event) => {
      event.preventDefault();
      const file = event.dataTransfer.files[0];
      if (file && this.#id !== null) {
        this.#module.load_file(this.#id, file.name, new Uint8Array(await file.arrayBuffer()));
      }
    });
    starting = starting.then(() => this.#start(canvas)).catch((error) =>
      this.#fail(`hairmesh failed to start: ${error?.message ?? error}`));
  }

  async #start(canvas) {
    // A preset given as a file: the viewer starts on the default look and
    // loads it (a bad file leaves the default, with a notice).
    const preset = this.getAttribute("preset") ?? "";
    const isFile = /\.json($|[?#])/.test(preset);
    const module = await wasmModule();
    this.#module = module;
    const onEvent = (kind, a, b) => this.#event(kind, a, b);
    this.#id = await module.start_embedded(canvas, lookHash(this, isFile ? "" : preset), viewerUrl, onEvent);
    if (isFile) {
      const response = await fetch(new URL(preset, document.baseURI));
      if (!response.ok) throw new Error(`preset ${preset}: HTTP ${response.status}`);
      module.load_preset_text(this.#id, await response.text());
    }
  }

  #event(kind, a, b) {
    if (kind === "state") {
      this.dataset.state = a;
      this.#status.className = `hairmesh-status ${a === "ready" ? "hidden" : a}`;
      if (a === "error" || a === "lost") this.#status.textContent = b;
      if (a === "error") this.dispatchEvent(new CustomEvent("error", { detail: { message: b } }));
      if (a === "ready" && !this.#ready) {
        this.#ready = true;
        this.dispatchEvent(new CustomEvent("ready", { detail: { preset: this.preset() } }));
      }
    } else if (kind === "change") {
      this.dispatchEvent(new CustomEvent("change", { detail: { preset: JSON.parse(a), hash: b } }));
    }
  }

  #fail(message) {
    this.dataset.state = "error";
    this.#status.className = "hairmesh-status error";
    this.#status.textContent = message;
    this.dispatchEvent(new CustomEvent("error", { detail: { message } }));
  }

  /** The current preset (an object), or null before the viewer started. */
  preset() {
    if (this.#id === null) return null;
    const json = this.#module.current_preset(this.#id);
    return json ? JSON.parse(json) : null;
  }

  /** Loads a preset (an object or JSON text) into this viewer. */
  load(preset) {
    if (this.#id === null) throw new Error("the hairmesh viewer has not started yet");
    const text = typeof preset === "string" ? preset : JSON.stringify(preset);
    this.#module.load_preset_text(this.#id, text);
  }

  /** What the last frame drew (strands, vertices, characters, ...). */
  stats() {
    if (this.#id === null) return null;
    return JSON.parse(this.#module.frame_stats(this.#id) || "{}");
  }
}

/** Devices the page's viewers created (one where WebGPU lets them share). */
export async function devicesCreated() {
  return (await wasmModule()).devices_created();
}

if (!customElements.get("hairmesh-viewer")) {
  customElements.define("hairmesh-viewer", HairmeshViewer);
}
