// The loss budget of a run (summary.loss_budget, telasto/sim/losses.py) as the run page's stacked bar: pure
// functions, tested with node (tests/frontend/loss_logic.test.mjs).

/** Mechanism families, in the bar's order, with their colours; a mechanism name is "<holder>:<kind>" or belt_*. */
export const FAMILIES = [
  { key: "belt", label: "belt deformation", color: "#3b6fd4" },
  { key: "impact", label: "contact (impact) damping", color: "#e0712c" },
  { key: "friction", label: "contact friction", color: "#2aa876" },
  { key: "bearing", label: "bearings and tensioner", color: "#8a5cc2" },
  { key: "vehicle", label: "ground, air and vehicle", color: "#b58a2a" },
];

/** The family a mechanism belongs to. */
export function familyOf(name) {
  if (name.startsWith("belt_")) return "belt";
  const kind = name.includes(":") ? name.split(":").pop() : name;
  if (kind === "impact") return "impact";
  if (kind === "friction") return "friction";
  if (kind === "bearing" || kind === "bearing_friction" || kind === "tensioner") return "bearing";
  return "vehicle";
}

/** Human label of a mechanism: "r_wheel:impact" -> "r_wheel impact", "belt_bending" -> "belt bending". */
export function mechanismLabel(name) {
  return name.replace(":", " ").replaceAll("_", " ");
}

/**
 * Segments of the stacked bar: one per mechanism above `minShare` of the motor power (the rest summed per
 * family as "other ..."), in family order, each {name, label, family, color, watts, share}; the remainder and
 * the kinetic energy's change are returned beside them, never hidden in a segment.
 */
export function budgetSegments(budget, minShare = 0.01) {
  if (!budget || !budget.mechanisms_w || !(budget.motor_w > 0)) return null;
  const motor = budget.motor_w;
  const color = Object.fromEntries(FAMILIES.map((f) => [f.key, f.color]));
  const segments = [];
  for (const family of FAMILIES) {
    const mine = Object.entries(budget.mechanisms_w).filter(([n]) => familyOf(n) === family.key);
    mine.sort((a, b) => b[1] - a[1]);
    let other = 0;
    for (const [name, watts] of mine) {
      if (watts / motor >= minShare) {
        segments.push({ name, label: mechanismLabel(name), family: family.key, color: color[family.key], watts, share: watts / motor });
      } else other += watts;
    }
    if (Math.abs(other) > 0) {
      segments.push({ name: `other ${family.key}`, label: `other ${family.label}`, family: family.key,
        color: color[family.key], watts: other, share: other / motor, other: true });
    }
  }
  return {
    motor_w: motor,
    segments,
    stored_change_w: budget.stored_change_w ?? 0,
    remainder_w: budget.remainder_w,
    remainder_pct: budget.remainder_pct,
    window_s: budget.window_s,
  };
}

/** Family totals (W), in family order: the bar's legend headline. */
export function familyTotals(budget) {
  const totals = Object.fromEntries(FAMILIES.map((f) => [f.key, 0]));
  for (const [name, watts] of Object.entries(budget?.mechanisms_w || {})) totals[familyOf(name)] += watts;
  return FAMILIES.map((f) => ({ ...f, watts: totals[f.key] })).filter((f) => f.watts !== 0);
}
