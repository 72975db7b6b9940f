// node --test: the run page's loss budget bar (frontend/static/js/loss_logic.js).
import { test } from "node:test";
import assert from "node:assert/strict";
import { budgetSegments, familyOf, familyTotals, mechanismLabel } from "../../frontend/static/js/loss_logic.js";

const BUDGET = {
  motor_w: 1000, stored_change_w: -1, remainder_w: 3, remainder_pct: 0.3, window_s: [6, 9],
  mechanisms_w: { belt_bending: 690, "rail:friction": 80, "sprocket:impact": 150, "r_wheel:bearing_friction": 3,
    "r_wheel:tensioner": 5, belt_shear: 2, "f_wheel:friction": 68, ground_compaction: 0 },
};

test("mechanisms fall into their families", () => {
  assert.equal(familyOf("belt_bending"), "belt");
  assert.equal(familyOf("r_wheel:impact"), "impact");
  assert.equal(familyOf("rail:friction"), "friction");
  assert.equal(familyOf("r_wheel:tensioner"), "bearing");
  assert.equal(familyOf("f_wheel:bearing_friction"), "bearing");
  assert.equal(familyOf("aero_drag"), "vehicle");
  assert.equal(mechanismLabel("r_wheel:bearing_friction"), "r wheel bearing friction");
});

test("small mechanisms are summed per family, the remainder stays outside the segments", () => {
  const bar = budgetSegments(BUDGET, 0.01);
  const names = bar.segments.map((s) => s.name);
  assert.deepEqual(names, ["belt_bending", "other belt", "sprocket:impact", "rail:friction", "f_wheel:friction", "other bearing"]);
  const other = bar.segments.find((s) => s.name === "other bearing");
  assert.equal(other.watts, 8);
  const total = bar.segments.reduce((sum, s) => sum + s.watts, 0) + bar.stored_change_w + bar.remainder_w;
  assert.equal(total, BUDGET.motor_w); // segments + kinetic change + remainder = motor: nothing hidden
  assert.equal(bar.remainder_w, 3);
});

test("no budget, or no motor power, draws no bar", () => {
  assert.equal(budgetSegments(null), null);
  assert.equal(budgetSegments({ ...BUDGET, motor_w: 0 }), null);
});

test("family totals for the legend", () => {
  const totals = Object.fromEntries(familyTotals(BUDGET).map((f) => [f.key, f.watts]));
  assert.deepEqual(totals, { belt: 692, impact: 150, friction: 148, bearing: 8 });
});
