// The log-in page: user name + password, or an API token; on success the server sets the session cookie.
import { api } from "./api.js";

const form = document.getElementById("login-form");
const error = document.getElementById("login-error");

function nextPage() {
  const next = new URLSearchParams(location.search).get("next") || "/";
  return next.startsWith("/") && !next.startsWith("//") ? next : "/";  // only paths of this site
}

form.addEventListener("submit", async (event) => {
  event.preventDefault();
  error.hidden = true;
  const token = document.getElementById("login-token").value.trim();
  const body = token
    ? { token }
    : { username: document.getElementById("login-user").value.trim(), password: document.getElementById("login-password").value };
  try {
    await api("/api/auth/login", { method: "POST", body });
    location.assign(nextPage());
  } catch (err) {
    error.textContent = err.status === 422 ? "Give a user name and password, or a token." : err.message;
    error.hidden = false;
  }
});
