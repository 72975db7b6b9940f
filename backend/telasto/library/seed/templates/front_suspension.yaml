# Front suspension of the thesis sled (thesis 5.10, figures 29-30): double wishbones, shocks, ski legs.
# For validation the skis are replaced by wheels (thesis 5.10). Hardpoints: thesis Attachment 2, mm.
name: thesis-front-suspension
type: template
template: front_suspension
description: Double-wishbone front suspension with ski legs; skis replaced by wheels for hard-road validation.
hardpoints:
  hpl_lower_arm_front_loc: {x_mm: -761.5125, y_mm: -13.5, z_mm: 10.1225, source: "thesis Attachment 2"}
  hpl_lower_arm_out_loc: {x_mm: -719.037, y_mm: -520.64, z_mm: -142.809, source: "thesis Attachment 2"}
  hpl_lower_arm_rear_loc: {x_mm: -475.303, y_mm: -14.0, z_mm: -40.344, source: "thesis Attachment 2"}
  hpl_shock_low_loc: {x_mm: -705.297, y_mm: -473.277, z_mm: -93.68, source: "thesis Attachment 2"}
  hpl_shock_up_loc: {x_mm: -553.627, y_mm: -197.924, z_mm: 277.002, source: "thesis Attachment 2"}
  hpl_ski_bushing_line_loc: {x_mm: -757.2175, y_mm: -524.234, z_mm: -263.988, source: "thesis Attachment 2"}
  hpl_skileg_low_loc: {x_mm: -757.2173, y_mm: -524.2342, z_mm: -263.9882, source: "thesis Attachment 2"}
  hpl_skileg_tierod_loc: {x_mm: -611.965, y_mm: -527.198, z_mm: -133.886, source: "thesis Attachment 2"}
  hpl_tierod_in_loc: {x_mm: -572.97, y_mm: -61.926, z_mm: 24.189, source: "thesis Attachment 2"}
  hpl_upper_arm_front_loc: {x_mm: -702.387, y_mm: -172.0, z_mm: 149.477, source: "thesis Attachment 2"}
  hpl_upper_arm_out_loc: {x_mm: -659.115, y_mm: -516.894, z_mm: 5.499, source: "thesis Attachment 2"}
  hpl_upper_arm_rear_loc: {x_mm: -503.825, y_mm: -172.0, z_mm: 114.4655, source: "thesis Attachment 2"}
  hps_chassis_loc: {x_mm: 0.0, y_mm: 0.0, z_mm: 0.0, source: "thesis Attachment 2"}
parts:
  lower_arm: {mass_kg: 1.5, inertia: {ixx_kgm2: 0.03, iyy_kgm2: 0.03, izz_kgm2: 0.05}, cm_at: hpl_lower_arm_out_loc, estimate: "steel A-arm ~0.5 m, ~1.5 kg per side; cm placed at the outer ball joint for want of a cm hardpoint"}
  upper_arm: {mass_kg: 1.2, inertia: {ixx_kgm2: 0.02, iyy_kgm2: 0.02, izz_kgm2: 0.04}, cm_at: hpl_upper_arm_out_loc, estimate: "steel A-arm ~0.45 m, ~1.2 kg per side; cm placed at the outer ball joint"}
  skileg: {mass_kg: 2.5, inertia: {ixx_kgm2: 0.02, iyy_kgm2: 0.02, izz_kgm2: 0.005}, cm_at: hpl_skileg_low_loc, estimate: "aluminium spindle ~2.5 kg per side"}
  ski_wheel: {mass_kg: 6.0, inertia: {ixx_kgm2: 0.06, iyy_kgm2: 0.12, izz_kgm2: 0.06}, cm_at: hpl_ski_bushing_line_loc, estimate: "small road wheel replacing the ski for validation (thesis 5.10), ~6 kg per side"}
joints:
  lower_arm_front: {type: revolute, part_i: lower_arm, part_j: chassis, at: hpl_lower_arm_front_loc, axis: x}
  lower_arm_rear: {type: revolute, part_i: lower_arm, part_j: chassis, at: hpl_lower_arm_rear_loc, axis: x}
  upper_arm_front: {type: revolute, part_i: upper_arm, part_j: chassis, at: hpl_upper_arm_front_loc, axis: x}
  upper_arm_rear: {type: revolute, part_i: upper_arm, part_j: chassis, at: hpl_upper_arm_rear_loc, axis: x}
  lower_ball: {type: spherical, part_i: skileg, part_j: lower_arm, at: hpl_lower_arm_out_loc}
  upper_ball: {type: spherical, part_i: skileg, part_j: upper_arm, at: hpl_upper_arm_out_loc}
  tierod: {type: spherical, part_i: skileg, part_j: chassis, at: hpl_skileg_tierod_loc}
  ski_wheel_axle: {type: revolute, part_i: ski_wheel, part_j: skileg, at: hpl_ski_bushing_line_loc}
force_elements:
  shock: {type: spring_damper, part_i: chassis, part_j: lower_arm, i_at: hpl_shock_up_loc, j_at: hpl_shock_low_loc, stiffness: shock_stiffness_n_per_m, damping: shock_damping_ns_per_m, free_length: shock_free_length_mm}
  ski_bushing: {type: bushing, part_i: ski_wheel, part_j: skileg, i_at: hpl_ski_bushing_line_loc, stiffness: ski_bushing_stiffness_n_per_m, damping: ski_bushing_damping_ns_per_m}
contacts:
  ski_wheel_road: {part_i: ski_wheel, part_j: terrain, material: rubber-on-asphalt, radius: ski_wheel_radius_mm}
parameters:
  shock_stiffness_n_per_m: {value: 18000.0, unit: N/m, min: 0.0, max: 1.0e6, estimate: "front coil-over ~100 lb/in"}
  shock_damping_ns_per_m: {value: 1500.0, unit: N*s/m, min: 0.0, max: 1.0e5, estimate: "front shock damping, order of magnitude"}
  shock_free_length_mm: {value: 470.0, unit: mm, min: 10.0, max: 2000.0, estimate: "slightly longer than the hardpoint distance ~450 mm (preload)"}
  ski_bushing_stiffness_n_per_m: {value: 200000.0, unit: N/m, min: 0.0, max: 1.0e8, estimate: "rubber ski-leg bushing, order of magnitude"}
  ski_bushing_damping_ns_per_m: {value: 500.0, unit: N*s/m, min: 0.0, max: 1.0e6, estimate: "rubber bushing damping, order of magnitude"}
  ski_wheel_radius_mm: {value: 150.0, unit: mm, min: 20.0, max: 500.0, estimate: "validation wheel radius; ski bottoms sit ~810 mm below the origin in the road file (thesis figure 32, OFFSET Z = -0.81 m)"}
  ski_contact_length_mm: {value: 800.0, unit: mm, min: 100.0, max: 2000.0, estimate: "running length of a trail ski's keel in contact with the snow (type 3); the thesis gives no ski geometry"}
  ski_width_mm: {value: 160.0, unit: mm, min: 50.0, max: 400.0, estimate: "width of one trail ski's running surface (type 3); the thesis gives no ski geometry"}
  ski_bump_travel_mm: {value: 230.0, unit: mm, min: 1.0, max: 400.0, estimate: "ski travel from full extension to full bump of a trail sled's double-wishbone front, ~9 in; the thesis gives no travel"}
  ski_rebound_travel_mm: {value: 0.0, unit: mm, min: 0.0, max: 200.0, estimate: "the design position is the shock's full extension: there the seeded shock (486 mm between its hardpoints) is longer than its free length (470 mm), so its coil carries no load (preload 0) and cannot extend further"}
  travel_stop_stiffness_n_per_m: {value: 500000.0, unit: N/m, min: 0.0, max: 1.0e8, estimate: "rubber bump and top-out stops of both sides at the ski, order of magnitude (as the rear bump stop)"}
  travel_stop_damping_ns_per_m: {value: 2000.0, unit: N*s/m, min: 0.0, max: 1.0e6, estimate: "about 0.3 of critical for the 20 kg front on the stop stiffness, so a stop contact does not ring"}
mounts:
  chassis: {direction: input, description: "the tunnel/bulkhead the arms hang from"}
