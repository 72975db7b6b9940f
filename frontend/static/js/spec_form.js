// A spec text area (YAML or JSON) posted to the studies API: the server's refusal shown as it is, and a confirm
// box offered when the server asks to confirm a study above its job limit. Used by /studies and /studies/{id}.
import { api, ApiError } from "./api.js";
import { checkSummary, refusalOf, specHeaders, specPath } from "./logic.js";

/** POST the text as YAML or JSON; resolves with the answer, rejects with an ApiError. */
export function postSpec(path, text, confirm = false) {
  return api(specPath(path, confirm), { method: "POST", body: text, headers: specHeaders(text) });
}

/**
 * Wire a form: `ids` names its text area, result line, error line, confirm box (and its label) and buttons.
 * `submitPath` is POSTed by the submit button, `onDone(answer)` gets the answer; `checkPath` (optional) by Check.
 */
export function specForm(ids, { submitPath, onDone, checkPath }) {
  const $ = (id) => document.getElementById(id);
  const text = $(ids.text), result = $(ids.result), error = $(ids.error);
  const confirmWrap = $(ids.confirmWrap), confirmBox = $(ids.confirm), confirmText = $(ids.confirmText);
  const buttons = [ids.submit, ids.check].filter(Boolean).map($);

  function reset() {
    error.textContent = "";
    result.textContent = "";
  }
  function askConfirm(nJobs, maxJobs) {
    confirmWrap.hidden = false;
    confirmText.textContent = `Queue all ${nJobs} jobs (more than the limit of ${maxJobs})`;
  }
  function showRefusal(err) {
    const status = err instanceof ApiError ? err.status : 0;
    const refusal = refusalOf(status, err instanceof ApiError ? err.detail : null, err.message);
    error.textContent = `Refused: ${refusal.message}`;
    if (refusal.confirm) askConfirm(refusal.nJobs, refusal.maxJobs);
  }
  async function busy(work) {
    buttons.forEach((b) => { b.disabled = true; });
    try { await work(); } catch (err) { showRefusal(err); } finally { buttons.forEach((b) => { b.disabled = false; }); }
  }

  text.addEventListener("input", () => {
    reset();
    confirmWrap.hidden = true;
    confirmBox.checked = false;
  });
  if (ids.check && checkPath) {
    $(ids.check).addEventListener("click", () => busy(async () => {
      reset();
      const check = await postSpec(checkPath, text.value, confirmBox.checked);
      result.textContent = checkSummary(check);
      if (check.confirm_required) askConfirm(check.n_jobs, check.max_jobs);
    }));
  }
  $(ids.submit).addEventListener("click", () => busy(async () => {
    reset();
    result.textContent = "Submitting…";
    try {
      await onDone(await postSpec(submitPath, text.value, confirmBox.checked));
    } finally {
      if (result.textContent === "Submitting…") result.textContent = "";
    }
  }));
  return { reset };
}
