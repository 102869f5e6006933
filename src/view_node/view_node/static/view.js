// The teaching view's page: everything it shows comes from the bridge's websocket
// (decoded bus words); no build step, no library.
"use strict";

const $ = (id) => document.getElementById(id);
const fmt = (v, d = 0) => (v === null || v === undefined ? "--" : Number(v).toFixed(d));
let ws = null, selected = null, colours = {}, info = {}, lastUpdate = null, sliderHeld = false;

// ---------------------------------------------------------------- architecture
async function loadArch() {
  const text = await (await fetch("/api/layout.svg")).text();
  $("arch").innerHTML = text;
  document.querySelectorAll("#arch .box").forEach((g) => {
    g.addEventListener("click", () => select(g.dataset.unit));
    g.addEventListener("mouseenter", () => highlight(g.dataset.unit, true));
    g.addEventListener("mouseleave", () => highlight(g.dataset.unit, false));
  });
}

function highlight(unit, on) {
  const bus = document.getElementById("bus-" + unit);
  if (bus && unit !== selected) bus.classList.toggle("hi", on);
}

function select(unit) {
  document.querySelectorAll("#arch .box.selected, #arch .bus.hi").forEach((e) => e.classList.remove("selected", "hi"));
  selected = unit;
  const box = document.getElementById("box-" + unit);
  if (box) box.classList.add("selected");
  const bus = document.getElementById("bus-" + unit);
  if (bus) bus.classList.add("hi");
  $("unit-title").textContent = unit;
  if (!$("fault-spec").value) $("fault-spec").placeholder = unit + ":kill@now";
  send({ select: unit });
}

function paintHealth(h) {
  colours = h.colours;
  for (const [bus, s] of Object.entries(h.buses)) {
    const g = document.getElementById("bus-" + bus);
    if (!g) continue;
    const colour = colours[s.state] || "#888";
    g.setAttribute("stroke", colour);
    g.dataset.state = s.state;
    const marker = s.state === "none" ? "none" : (s.state === "ok" ? "ok" : (s.state === "degraded" ? "warn" : "bad"));
    g.querySelectorAll(".branch").forEach((p) => p.setAttribute("marker-end", `url(#arrow-${marker})`));
    const rate = document.getElementById("rate-" + bus);
    if (rate) rate.textContent = s.state === "none" ? "" : `${Math.round(s.rate_wps)}/s`;
    const box = document.getElementById("box-" + bus);
    if (box) {
      box.classList.remove("state-ok", "state-degraded", "state-failed", "state-silent", "state-none");
      box.classList.add("state-" + s.state);
      box.dataset.state = s.state;
    }
  }
}

// ---------------------------------------------------------------- one unit
function paintUnit(u) {
  if (!u || u.unit !== selected) return;
  if (u.error) { $("unit-health").textContent = u.error; return; }
  const h = u.health;
  $("unit-title").textContent = `${u.unit} (${u.equipment}, SDI ${u.sdi})`;
  $("unit-health").innerHTML = `${u.description}<br>` + (h ? `bus <b class="src-${h.state}">${h.state}</b>, ` +
    `${h.rate_wps} words/s, last frame ${fmt(h.age_s, 2)} s ago, worst SSM ${h.worst_ssm}, ` +
    `${h.stale_labels} stale, ${h.ncd_labels} no computed data` : "no bus") +
    (u.faults.length ? `<br><b class="src-failed">active faults: ${u.faults.join(", ")}</b>` : "");
  const ports = u.ports.map((p) => {
    const srcs = p.sources.map((s) => {
      const st = (p.source_state || {})[s] || "none";
      const sel = Array.isArray(p.selected) ? p.selected.includes(s) : p.selected === s;
      return `<span class="src-${st}${sel ? " sel" : ""}">${s}</span>`;
    }).join(" ");
    return `<tr><td>${p.port}</td><td>${p.channel ? "analog line" : p.select}</td><td>${srcs}</td></tr>`;
  });
  $("unit-ports").tBodies[0].innerHTML = ports.join("");
  const rows = u.labels.map((l) => `<tr><td>${l.octal}</td><td>${l.name}${l.sdi !== null && l.sdi !== undefined ? " sdi" + l.sdi : ""}</td>` +
    `<td>${l.value === null ? "" : l.value}</td><td>${l.unit}</td><td class="ssm-${l.ssm}">${l.ssm}</td>` +
    `<td>${fmt(l.age_s, 2)}</td></tr>`);
  $("unit-labels").tBodies[0].innerHTML = rows.join("");
}

// ---------------------------------------------------------------- PFD
function drawPfd(p) {
  const c = $("pfd"), g = c.getContext("2d"), W = c.width, H = c.height;
  g.fillStyle = "#000"; g.fillRect(0, 0, W, H);
  const cx = W / 2, cy = H / 2 + 10, pxPerDeg = 5;
  // attitude
  g.save(); g.beginPath(); g.rect(70, 40, W - 140, H - 80); g.clip();
  if (p.pitch_deg !== null && p.roll_deg !== null) {
    g.translate(cx, cy); g.rotate(-p.roll_deg * Math.PI / 180); g.translate(0, p.pitch_deg * pxPerDeg);
    g.fillStyle = "#2a6ad1"; g.fillRect(-400, -800, 800, 800);
    g.fillStyle = "#8a5a2b"; g.fillRect(-400, 0, 800, 800);
    g.strokeStyle = "#fff"; g.lineWidth = 1; g.font = "10px sans-serif"; g.fillStyle = "#fff";
    for (let d = -30; d <= 30; d += 5) {
      if (!d) continue;
      const y = -d * pxPerDeg, w = d % 10 ? 15 : 30;
      g.beginPath(); g.moveTo(-w, y); g.lineTo(w, y); g.stroke();
      if (!(d % 10)) g.fillText(String(Math.abs(d)), w + 3, y + 3);
    }
    g.beginPath(); g.moveTo(-400, 0); g.lineTo(400, 0); g.stroke();
  } else { g.fillStyle = "#400"; g.fillRect(0, 0, W, H); g.fillStyle = "#f44"; g.fillText("ATT", cx - 10, cy); }
  g.restore();
  g.strokeStyle = "#ff0"; g.lineWidth = 3;
  g.beginPath(); g.moveTo(cx - 50, cy); g.lineTo(cx - 15, cy); g.moveTo(cx + 15, cy); g.lineTo(cx + 50, cy); g.stroke();
  // tapes
  tape(g, 4, 40, 60, H - 80, p.cas_kt, 10, 1, p.target_speed_kt, "kt");
  tape(g, W - 64, 40, 60, H - 80, p.altitude_ft, 100, 0.08, p.target_altitude_ft, "ft");
  // FMA
  g.fillStyle = "#0f0"; g.font = "11px monospace";
  g.fillText(p.fma || "(no FMA)", 6, 14);
  g.fillStyle = "#fff"; g.fillText(p.mach !== null ? "M" + fmt(p.mach, 3) : "", 6, H - 6);
  if (p.radio_height_ft !== null && p.radio_height_ft < 2500) g.fillText("RA " + fmt(p.radio_height_ft), cx - 20, H - 44);
  g.fillText("V/S " + fmt(p.vs_fpm), W - 120, H - 6);
  // ILS deviations: localizer below the sphere, glideslope right of it (dots: 0.0775 DDM loc, 0.0875 DDM G/S per 2 dots)
  devScale(g, cx, H - 30, true, p.loc_ddm, 0.0775);
  devScale(g, W - 80, cy, false, p.gs_ddm, 0.0875);
}

function tape(g, x, y, w, h, value, step, pxPerUnit, target, unit) {
  g.fillStyle = "#333"; g.fillRect(x, y, w, h);
  if (value === null || value === undefined) { g.fillStyle = "#f44"; g.fillText(unit === "kt" ? "SPD" : "ALT", x + 15, y + h / 2); return; }
  const mid = y + h / 2;
  g.save(); g.beginPath(); g.rect(x, y, w, h); g.clip();
  g.strokeStyle = "#fff"; g.fillStyle = "#fff"; g.font = "10px monospace";
  const span = h / 2 / pxPerUnit, first = Math.floor((value - span) / step) * step;
  for (let v = first; v <= value + span; v += step) {
    const yy = mid - (v - value) * pxPerUnit;
    g.beginPath(); g.moveTo(x + w - 8, yy); g.lineTo(x + w, yy); g.stroke();
    if (unit === "kt" ? v % 20 === 0 : v % 500 === 0) g.fillText(String(v), x + 3, yy + 3);
  }
  if (target !== null && target !== undefined) {
    const ty = mid - (target - value) * pxPerUnit;
    g.fillStyle = "#f0f"; g.fillRect(x + w - 6, ty - 3, 6, 6);
  }
  g.restore();
  g.fillStyle = "#000"; g.fillRect(x, mid - 9, w, 18); g.strokeStyle = "#fff"; g.strokeRect(x, mid - 9, w, 18);
  g.fillStyle = "#fff"; g.font = "bold 12px monospace"; g.fillText(fmt(value), x + 4, mid + 4);
}

function devScale(g, x, y, horizontal, ddm, ddmPerTwoDots) {
  g.strokeStyle = "#fff"; g.lineWidth = 1;
  for (const d of [-2, -1, 1, 2]) {
    const px = d * 18;
    g.beginPath(); g.arc(horizontal ? x + px : x, horizontal ? y : y + px, 3, 0, 2 * Math.PI); g.stroke();
  }
  if (ddm === null || ddm === undefined) return;
  // positive localizer DDM: fly right (the deviation bar is left of centre, so the localizer is to the right)
  const dots = Math.max(-2.5, Math.min(2.5, ddm / ddmPerTwoDots * 2));
  g.fillStyle = "#f0f";
  const px = -dots * 18;
  g.beginPath();
  if (horizontal) g.moveTo(x + px, y - 7), g.lineTo(x + px + 6, y), g.lineTo(x + px, y + 7), g.lineTo(x + px - 6, y);
  else g.moveTo(x - 7, y + px), g.lineTo(x, y + px - 6), g.lineTo(x + 7, y + px), g.lineTo(x, y + px + 6);
  g.fill();
}

// ---------------------------------------------------------------- ND
function drawNd(n) {
  const c = $("nd"), g = c.getContext("2d"), W = c.width, H = c.height;
  g.fillStyle = "#000"; g.fillRect(0, 0, W, H);
  const ax = W / 2, ay = H - 60, rangeNm = 20, pxPerNm = (H - 80) / rangeNm;
  const up = n.track_deg !== null ? n.track_deg : (n.heading_deg || 0);
  g.strokeStyle = "#fff"; g.lineWidth = 1;
  for (const f of [0.5, 1]) { g.beginPath(); g.arc(ax, ay, (H - 80) * f, Math.PI, 2 * Math.PI); g.stroke(); }
  g.fillStyle = "#fff"; g.font = "10px monospace"; g.fillText(String(rangeNm / 2), ax + 4, ay - (H - 80) / 2 - 2);
  g.fillText("TRK " + fmt(((up % 360) + 360) % 360) + "\u00b0", ax - 28, 12);
  if (n.lat_deg === null) { g.fillStyle = "#f44"; g.fillText("MAP (no position)", ax - 50, ay - 80); return; }
  const toXY = (lat, lon) => {
    const dn = (lat - n.lat_deg) * 60, de = (lon - n.lon_deg) * 60 * Math.cos(n.lat_deg * Math.PI / 180);
    const a = up * Math.PI / 180, x = de * Math.cos(a) - dn * Math.sin(a), y = de * Math.sin(a) + dn * Math.cos(a);  // track up
    return [ax + x * pxPerNm, ay - y * pxPerNm];
  };
  // the flown track (the FMC's positions) and the active leg to the FMC's waypoint
  g.strokeStyle = "#0cf"; g.beginPath();
  (n.trail || []).forEach(([la, lo], i) => { const [x, y] = toXY(la, lo); i ? g.lineTo(x, y) : g.moveTo(x, y); });
  g.stroke();
  if (n.active_waypoint) {
    const [x, y] = toXY(n.active_waypoint[0], n.active_waypoint[1]);
    g.strokeStyle = "#f0f"; g.lineWidth = 2; g.beginPath(); g.moveTo(ax, ay); g.lineTo(x, y); g.stroke();
    g.fillStyle = "#f0f"; g.fillText(`WPT ${fmt(n.distance_to_go_nm, 1)} NM`, x + 6, y);
  }
  // VOR bearing pointer (to the station: the radial + 180) and the DME distance
  if (n.vor_bearing_deg !== null) {
    const to = (n.vor_bearing_deg + 180 - up) * Math.PI / 180;
    g.strokeStyle = "#0f0"; g.lineWidth = 1.5; g.beginPath();
    g.moveTo(ax - Math.sin(to) * 60, ay + Math.cos(to) * 60); g.lineTo(ax + Math.sin(to) * 120, ay - Math.cos(to) * 120); g.stroke();
  }
  g.fillStyle = "#fff";
  g.beginPath(); g.moveTo(ax, ay - 12); g.lineTo(ax - 8, ay + 8); g.lineTo(ax + 8, ay + 8); g.closePath(); g.fill();
  g.fillStyle = "#0f0"; g.fillText(`VOR ${freq(n.vor_frequency)}  DME ${fmt(n.dme_nm, 1)}`, 4, H - 6);
  g.fillStyle = "#fff"; g.fillText(`GS ${fmt(n.ground_speed_kt)}  XTK ${fmt(n.cross_track_nm, 2)}`, 4, 24);
}

function freq(f) {
  if (!f) return "---.--";
  const mhz = 100 + (f.tens_mhz || 0) * 10 + (f.units_mhz || 0) + (f.tenths_mhz || 0) / 10 + (f.hundredths_mhz || 0) / 100;
  return mhz.toFixed(2);
}

// ---------------------------------------------------------------- EICAS, CDU
function paintEicas(e) {
  if (!e.available) { $("eicas").textContent = "no EICAS bus words"; return; }
  const cell = (eng, k, d) => `<td class="${eng[k + "_colour"]}${eng[k + "_red_box"] ? " redbox" : ""}">${fmt(eng[k], d)}</td>`;
  const row = (name, k, d) => `<tr><td>${name}</td>${e.engines.map((eng) => cell(eng, k, d)).join("")}</tr>`;
  let html = `<table><tr><td></td>${e.engines.map((_, i) => `<td>ENG ${i + 1}</td>`).join("")}</tr>` +
    row("N1 %", "n1", 1) + row("EGT C", "egt", 0) + row("N2 %", "n2", 1) + row("FF kg/h", "ff", 0) +
    row("OIL P", "oil_press", 0) + row("OIL T", "oil_temp", 0) + "</table><hr>";
  if (e.messages === null) html += `<div class="red">MESSAGE LIST INVALID</div>`;
  else html += (e.messages.length ? e.messages.map((m) => `<div class="msg-${m.level}">${m.text}</div>`).join("") : "<div>(no messages)</div>");
  $("eicas").innerHTML = html;
}

const CDU_KEYS = ["L1", "L2", "L3", "L4", "L5", "L6", "R1", "R2", "R3", "R4", "R5", "R6",
  "INIT REF", "RTE", "LEGS", "PROG", "POS", "PREV PAGE", "NEXT PAGE", "EXEC", "CLR", "DEL"];
let cduFmc = null;
function paintCdu(c) {
  $("cdu-screen").textContent = c.lines.join("\n");
  $("cdu-note").textContent = c.available ? `the CDU of ${c.fmc}` : c.reason;
  cduFmc = c.available ? c.fmc : null;
  if (!$("cdu-keys").childElementCount) {
    for (const k of CDU_KEYS) {
      const b = document.createElement("button"); b.textContent = k; b.dataset.key = k;
      b.addEventListener("click", () => { if (cduFmc) send({ cdu_key: k, fmc: cduFmc }); });
      $("cdu-keys").appendChild(b);
    }
    const t = document.createElement("input"); t.id = "cdu-type"; t.placeholder = "type: A-Z 0-9 . / - +"; t.size = 14;
    t.addEventListener("keydown", (ev) => {
      if (!cduFmc) return;
      const ch = ev.key === " " ? "SP" : ev.key.toUpperCase();
      if (/^[A-Z0-9./+-]$/.test(ch) || ch === "SP") send({ cdu_key: ch, fmc: cduFmc });
      else if (ev.key === "Backspace") send({ cdu_key: "CLR", fmc: cduFmc });
      else if (ev.key === "Enter") return;
      ev.preventDefault();
    });
    $("cdu-keys").appendChild(t);
  }
  for (const b of $("cdu-keys").children) b.disabled = !c.available;
}

// ---------------------------------------------------------------- updates
function onUpdate(u) {
  lastUpdate = u;
  info = u.info;
  paintHealth(u.health);
  $("sim-time").textContent = clock(u.health.t_s);
  const lag = u.newest_frame_wall ? Date.now() / 1000 - u.newest_frame_wall : null;
  $("lag").textContent = lag === null ? "--" : `${lag.toFixed(2)} s`;
  $("lag").dataset.seconds = lag === null ? "" : lag.toFixed(3);
  const p = u.cockpit.pfd, n = u.cockpit.nd;
  $("phase").textContent = p.phase || "";
  $("pfd-cas").textContent = fmt(p.cas_kt, 1); $("pfd-alt").textContent = fmt(p.altitude_ft);
  $("pfd-vs").textContent = fmt(p.vs_fpm); $("pfd-ra").textContent = fmt(p.radio_height_ft);
  $("pfd-fma").textContent = p.fma || "--";
  $("nd-lat").textContent = fmt(n.lat_deg, 5); $("nd-lon").textContent = fmt(n.lon_deg, 5);
  $("nd-src").textContent = n.position_source || "-"; $("nd-gs").textContent = fmt(n.ground_speed_kt);
  $("nd-vor").textContent = n.vor_bearing_deg === null ? "--" : `${freq(n.vor_frequency)} radial ${fmt(((n.vor_bearing_deg % 360) + 360) % 360)}`;
  $("nd-dme").textContent = fmt(n.dme_nm, 1);
  $("nd-wind").textContent = n.wind_speed_kt === null ? "--" : `${fmt(((n.wind_dir_deg % 360) + 360) % 360)}/${fmt(n.wind_speed_kt)}`;
  document.body.dataset.simTime = u.health.t_s;
  drawPfd(p); drawNd(n); paintEicas(u.cockpit.eicas); paintCdu(u.cockpit.cdu);
  if (u.unit) paintUnit(u.unit);
  if (info.mode === "replay" && !sliderHeld) $("slider").value = info.t_s;
}

function clock(t) {
  if (t === null || t === undefined) return "--";
  const h = Math.floor(t / 3600), m = Math.floor(t / 60) % 60, s = (t % 60).toFixed(1).padStart(4, "0");
  return `${h}:${String(m).padStart(2, "0")}:${s}`;
}

function send(obj) { if (ws && ws.readyState === 1) ws.send(JSON.stringify(obj)); }

function connect() {
  ws = new WebSocket(`ws://${location.host}/ws`);
  ws.onopen = () => { $("conn").textContent = "connected"; $("conn").className = "ok"; if (selected) send({ select: selected }); };
  ws.onclose = () => { $("conn").textContent = "offline"; $("conn").className = "bad"; setTimeout(connect, 1000); };
  ws.onmessage = (ev) => {
    const m = JSON.parse(ev.data);
    if (m.type === "hello") {
      info = m.info;
      $("mode").textContent = info.mode === "live" ? `live, ROS domain ${info.domain}` : `replay of ${info.file}`;
      if (info.mode === "replay") {
        $("replay").hidden = false; $("slider").min = info.start_s; $("slider").max = info.end_s;
      }
    } else if (m.type === "update") onUpdate(m);
    else if (m.type === "fault_result") {
      $("fault-result").textContent = m.message; $("fault-result").className = m.ok ? "ok" : "err";
    }
  };
}

$("fault-form").addEventListener("submit", (ev) => {
  ev.preventDefault();
  const spec = $("fault-spec").value.trim() || $("fault-spec").placeholder;
  $("fault-result").textContent = "sending " + spec; $("fault-result").className = "";
  send({ fault: spec });
});
$("slider").addEventListener("input", () => { sliderHeld = true; });
$("slider").addEventListener("change", () => { send({ seek: Number($("slider").value) }); sliderHeld = false; });
$("play").addEventListener("click", () => {
  const paused = $("play").textContent === "play";
  send({ play: paused ? Number($("speed").value) : 0 });
  $("play").textContent = paused ? "pause" : "play";
});
$("speed").addEventListener("change", () => { if ($("play").textContent === "pause") send({ play: Number($("speed").value) }); });

loadArch().then(connect);
