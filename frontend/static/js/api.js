// Shared helpers of the workbench pages: JSON calls with readable errors, DOM building, toasts, formatting.

export class ApiError extends Error {
  constructor(status, detail) {
    super(ApiError.describe(detail) || `HTTP ${status}`);
    this.status = status;
    this.detail = detail;
  }
  static describe(detail) {
    if (detail == null) return "";
    if (typeof detail === "string") return detail;
    if (Array.isArray(detail)) {
      return detail.map((d) => `${(d.loc || []).filter((p) => p !== "body").join(".") || "input"}: ${d.msg}`).join("; ");
    }
    if (typeof detail === "object" && detail.msg) return detail.line ? `line ${detail.line}: ${detail.msg}` : detail.msg;
    return JSON.stringify(detail);
  }
}

// Team mode: the project the pages work in (names and new items), chosen in the top bar; none = "default".
const PROJECT_KEY = "telasto.project";
const UNSCOPED = /^\/api\/(auth|tokens|projects|health|terra)\b/;

export function currentProject() {
  try { return localStorage.getItem(PROJECT_KEY) || ""; } catch { return ""; }
}

export function withProject(path) {
  const project = currentProject();
  if (!project || !path.startsWith("/api/") || UNSCOPED.test(path) || /[?&]project=/.test(path)) return path;
  return `${path}${path.includes("?") ? "&" : "?"}project=${encodeURIComponent(project)}`;
}

export async function api(path, { method = "GET", body, headers = {}, raw = false } = {}) {
  path = withProject(path);
  const init = { method, headers: { Accept: "application/json", ...headers } };
  if (body !== undefined) {
    if (typeof body === "string") init.body = body;
    else { init.body = JSON.stringify(body); init.headers["Content-Type"] = "application/json"; }
  }
  let response;
  try { response = await fetch(path, init); } catch (err) { throw new ApiError(0, "cannot reach the server"); }
  if (response.status === 401 && !path.startsWith("/api/auth/")) {
    // team mode and no (or a revoked) session: back to the log-in page, then here again
    location.assign(`/login?next=${encodeURIComponent(location.pathname + location.search)}`);
  }
  if (!response.ok) {
    let detail = response.statusText;
    try { detail = (await response.json()).detail ?? detail; } catch { /* not JSON */ }
    throw new ApiError(response.status, detail);
  }
  if (raw) return response;
  return response.status === 204 ? null : response.json();
}

export function el(tag, attrs = {}, ...children) {
  const node = document.createElement(tag);
  for (const [key, value] of Object.entries(attrs)) {
    if (value === false || value == null) continue;
    if (key === "class") node.className = value;
    else if (key === "text") node.textContent = value;
    else if (key.startsWith("on")) node.addEventListener(key.slice(2), value);
    else node.setAttribute(key, value === true ? "" : value);
  }
  for (const child of children.flat()) {
    if (child != null) node.append(child instanceof Node ? child : document.createTextNode(String(child)));
  }
  return node;
}

export function toast(message, kind = "") {
  const box = document.getElementById("toasts");
  if (!box) return;
  const item = el("div", { class: `toast ${kind}` }, message);
  box.append(item);
  setTimeout(() => item.remove(), 5000);
}

export function fmt(value, digits = 1) {
  return typeof value === "number" && Number.isFinite(value) ? value.toFixed(digits) : "–";
}

export function fmtTime(iso) {
  if (!iso) return "–";
  const date = new Date(iso);
  return Number.isNaN(date.getTime()) ? iso : date.toLocaleString([], { dateStyle: "short", timeStyle: "short" });
}

export function badge(state) {
  return el("span", { class: `badge ${state}` }, state);
}

export function progressBar(fraction, label) {
  const pct = Math.round(100 * Math.min(Math.max(fraction || 0, 0), 1));
  return el("div", { class: "progress", role: "progressbar", "aria-valuenow": pct, "aria-valuemin": 0,
    "aria-valuemax": 100, "aria-label": label || "progress" }, el("span", { style: `width:${pct}%` }));
}

export function metric(label, value, unit) {
  return el("div", { class: "metric" }, el("div", { class: "label" }, label),
    el("div", {}, el("span", { class: "value" }, value), el("span", { class: "unit" }, unit)));
}

// The account box of the top bar (team mode only): who is logged in, and a log-out.
async function showAccount() {
  const box = document.getElementById("account");
  if (!box || document.body.dataset.page === "login") return;
  let me;
  try { me = await api("/api/auth/me"); } catch { return; }
  if (!me.team_mode) return;
  const logout = el("button", { class: "btn link", type: "button", onclick: async () => {
    await api("/api/auth/logout", { method: "POST" }).catch(() => null);
    location.assign("/login");
  } }, "Log out");
  const names = Object.keys(me.projects || {}).filter((name) => name !== "builtin");
  const picker = el("select", { "aria-label": "Project", onchange: () => {
    try { localStorage.setItem(PROJECT_KEY, picker.value); } catch { /* private mode */ }
    location.reload();
  } }, ...names.map((name) => el("option", { value: name, selected: name === (currentProject() || "default") },
    `${name} (${me.projects[name]})`)));
  box.replaceChildren(...(names.length ? [picker] : []), el("span", { class: "who", title: "logged in" }, me.name), logout);
}
if (typeof document !== "undefined") showAccount();
