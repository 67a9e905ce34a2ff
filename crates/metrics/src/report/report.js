// manylight report viewer: decodes the embedded half-float images, tone maps them at the chosen
// exposure (2^e · v, sRGB-encoded, clamped), and draws every view with one shared zoom and pan.
"use strict";
(function () {
  const status = document.getElementById("status");
  window.addEventListener("error", (e) => {
    status.textContent = "report-error: " + e.message;
    status.className = "bad";
  });
  window.addEventListener("unhandledrejection", (e) => {
    status.textContent = "report-error: " + (e.reason && e.reason.message ? e.reason.message : e.reason);
    status.className = "bad";
  });
  const D = JSON.parse(document.getElementById("report-data").textContent);
  const W = D.width, H = D.height, N = W * H;

  // Half floats → Float32Array via a 65536-entry table.
  const half = new Float32Array(65536);
  for (let h = 0; h < 65536; h++) {
    const s = h & 0x8000 ? -1 : 1, e = (h >> 10) & 31, m = h & 1023;
    half[h] = s * (e === 0 ? m * Math.pow(2, -24) : e === 31 ? (m ? NaN : Infinity)
      : (1 + m / 1024) * Math.pow(2, e - 15));
  }
  function bytes(b64) {
    const s = atob(b64), u = new Uint8Array(s.length);
    for (let i = 0; i < s.length; i++) u[i] = s.charCodeAt(i);
    return u;
  }
  const sources = []; // {label, canvas (W×H offscreen), values (Float32Array) | null}
  for (const im of D.images) {
    const u = bytes(im.f16), v = new Float32Array(3 * N);
    for (let i = 0; i < 3 * N; i++) v[i] = half[u[2 * i] | (u[2 * i + 1] << 8)];
    const c = document.createElement("canvas");
    c.width = W; c.height = H;
    sources.push({ label: im.label, canvas: c, values: v });
  }
  const pending = [];
  for (const m of D.maps) {
    const c = document.createElement("canvas");
    c.width = W; c.height = H;
    const img = new Image();
    const src = { label: m.label, canvas: c, values: null };
    pending.push(new Promise((ok) => {
      img.onload = () => { c.getContext("2d").drawImage(img, 0, 0); ok(); };
      img.onerror = () => { status.textContent = "report-error: error map did not decode"; ok(); };
    }));
    img.src = "data:image/png;base64," + m.png;
    sources.push(src);
  }

  // Tone mapping.
  const srgb = (x) => (x <= 0.0031308 ? 12.92 * x : 1.055 * Math.pow(x, 1 / 2.4) - 0.055);
  function toneMap(exposure) {
    const k = Math.pow(2, exposure);
    for (const s of sources) {
      if (!s.values) continue;
      const ctx = s.canvas.getContext("2d"), out = ctx.createImageData(W, H);
      for (let i = 0; i < N; i++) {
        for (let c = 0; c < 3; c++) {
          const v = s.values[3 * i + c] * k;
          out.data[4 * i + c] = v > 0 ? Math.min(255, Math.round(255 * srgb(Math.min(v, 1)))) : 0;
        }
        out.data[4 * i + 3] = 255;
      }
      ctx.putImageData(out, 0, 0);
    }
  }

  // Views: every canvas with data-src draws that source with the shared transform; view.z is the
  // zoom relative to fitting the whole image into each canvas.
  const view = { z: 1, cx: W / 2, cy: H / 2 };
  const showCrops = document.getElementById("show-crops");
  const zoomOf = (c) => view.z * Math.min(c.width / W, c.height / H);
  const views = Array.from(document.querySelectorAll("canvas[data-src]"));
  const flipCanvas = document.getElementById("flip-view");
  const pickA = document.getElementById("flip-a"), pickB = document.getElementById("flip-b");
  let flipShowsB = false;
  function fit() {
    view.z = 1;
    view.cx = W / 2; view.cy = H / 2;
  }
  function drawView(c, s) {
    const ctx = c.getContext("2d"), z = zoomOf(c);
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = "#222";
    ctx.fillRect(0, 0, c.width, c.height);
    ctx.imageSmoothingEnabled = z < 1;
    ctx.setTransform(z, 0, 0, z, c.width / 2 - view.cx * z, c.height / 2 - view.cy * z);
    ctx.drawImage(s.canvas, 0, 0);
    if (!showCrops.checked) return;
    ctx.lineWidth = 1.5 / z;
    ctx.strokeStyle = ctx.fillStyle = "#3cf";
    ctx.font = 12 / z + "px sans-serif";
    D.crops.forEach((r, k) => {
      ctx.strokeRect(r.x, r.y, r.size, r.size);
      ctx.fillText(String(k + 1), r.x + 2 / z, r.y + 12 / z);
    });
  }
  function redraw() {
    for (const c of views) drawView(c, sources[+c.dataset.src]);
    const s = sources[+(flipShowsB ? pickB : pickA).value];
    drawView(flipCanvas, s);
    document.getElementById("flip-label").textContent = s.label;
    for (const c of document.querySelectorAll("canvas[data-crop]")) {
      const r = D.crops[+c.dataset.crop], ctx = c.getContext("2d");
      ctx.imageSmoothingEnabled = false;
      ctx.drawImage(sources[+c.dataset.of].canvas, r.x, r.y, r.size, r.size, 0, 0, c.width, c.height);
    }
  }

  // Zoom about the pointer, pan by dragging, double-click to fit.
  let drag = null;
  for (const c of views.concat([flipCanvas])) {
    const toImage = (e) => {
      const b = c.getBoundingClientRect();
      const px = (e.clientX - b.left) * (c.width / b.width), py = (e.clientY - b.top) * (c.height / b.height);
      return [view.cx + (px - c.width / 2) / zoomOf(c), view.cy + (py - c.height / 2) / zoomOf(c)];
    };
    c.addEventListener("wheel", (e) => {
      e.preventDefault();
      const [ix, iy] = toImage(e), f = e.deltaY < 0 ? 1.25 : 0.8;
      view.z = Math.min(256, Math.max(0.05, view.z * f));
      const [jx, jy] = toImage(e);
      view.cx += ix - jx; view.cy += iy - jy;
      redraw();
    }, { passive: false });
    c.addEventListener("mousedown", (e) => { drag = { x: e.clientX, y: e.clientY, c }; });
    c.addEventListener("dblclick", () => { fit(); redraw(); });
    c.addEventListener("mousemove", (e) => probe(...toImage(e)));
  }
  window.addEventListener("mouseup", () => { drag = null; });
  window.addEventListener("mousemove", (e) => {
    if (!drag) return;
    const b = drag.c.getBoundingClientRect(), k = drag.c.width / b.width;
    view.cx -= ((e.clientX - drag.x) * k) / zoomOf(drag.c);
    view.cy -= ((e.clientY - drag.y) * k) / zoomOf(drag.c);
    drag.x = e.clientX; drag.y = e.clientY;
    redraw();
  });
  function probe(x, y) {
    x = Math.floor(x); y = Math.floor(y);
    const out = document.getElementById("probe");
    if (x < 0 || y < 0 || x >= W || y >= H) { out.textContent = ""; return; }
    const i = 3 * (y * W + x);
    out.textContent = "pixel (" + x + ", " + y + ")  " + sources.filter((s) => s.values).map((s) =>
      s.label + ": " + [0, 1, 2].map((c) => s.values[i + c].toPrecision(4)).join(" ")).join("  |  ");
  }

  // Controls.
  showCrops.addEventListener("change", redraw);
  const exposure = document.getElementById("exposure"), expOut = document.getElementById("exposure-value");
  function setExposure() {
    expOut.textContent = (+exposure.value).toFixed(1);
    toneMap(+exposure.value);
    redraw();
  }
  exposure.addEventListener("input", setExposure);
  document.getElementById("exposure-reset").addEventListener("click", () => { exposure.value = 0; setExposure(); });
  document.getElementById("fit").addEventListener("click", () => { fit(); redraw(); });
  const toggle = () => { flipShowsB = !flipShowsB; redraw(); };
  document.getElementById("flip-toggle").addEventListener("click", toggle);
  pickA.addEventListener("change", redraw);
  pickB.addEventListener("change", redraw);
  window.addEventListener("keydown", (e) => {
    if (e.key === " " && e.target.tagName !== "SELECT") { e.preventDefault(); toggle(); }
  });
  let timer = null;
  document.getElementById("flip-auto").addEventListener("change", (e) => {
    if (timer) clearInterval(timer);
    timer = e.target.checked ? setInterval(toggle, 500) : null;
  });
  document.querySelectorAll("[data-zoom-crop]").forEach((el) => el.addEventListener("click", () => {
    const r = D.crops[+el.dataset.zoomCrop];
    view.cx = r.x + r.size / 2; view.cy = r.y + r.size / 2;
    view.z = Math.min(W, H) / r.size;
    redraw();
  }));

  // With #selftest in the address, exercise the controls once (used by the browser test).
  function selfTest() {
    const check = (ok, what) => { if (!ok) throw new Error("selftest: " + what); };
    const label = document.getElementById("flip-label").textContent;
    toggle();
    check(document.getElementById("flip-label").textContent !== label, "flip did not change the image");
    toggle();
    exposure.value = 2; setExposure();
    check(expOut.textContent === "2.0", "exposure display");
    const z = view.z;
    views[0].dispatchEvent(new WheelEvent("wheel", { deltaY: -100, clientX: 10, clientY: 10, cancelable: true }));
    check(view.z > z, "wheel did not zoom");
    const crop = document.querySelector("[data-zoom-crop]");
    if (crop) { crop.click(); check(view.z > 1, "crop zoom"); }
    fit(); exposure.value = 0; setExposure();
    return " selftest";
  }

  fit();
  setExposure();
  Promise.all(pending).then(() => {
    redraw();
    const extra = location.hash === "#selftest" ? selfTest() : "";
    if (!status.textContent.startsWith("report-error")) {
      status.textContent = "report-ok" + extra;
      status.className = "ok";
    }
  });
})();
