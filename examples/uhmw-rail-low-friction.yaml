# A material variant: a low-friction slider (a graphite-filled UHMW-PE wear strip) for the rail. To use it,
# copy the rear-suspension template and point its rails_track contact at this material.
# Import with `telasto import examples/uhmw-rail-low-friction.yaml`.
telasto_bundle: 1
specs:
  - name: steel-clip-on-graphite-uhmwpe
    type: material
    template: friction_pair
    description: Steel track clip on graphite-filled UHMW-PE (dry).
    surfaces: [steel, uhmwpe-graphite]
    mu_static: {value: 0.15, estimate: "filled UHMW-PE grades claim ~30-40 % lower friction than virgin UHMW-PE (0.25)"}
    mu_dynamic: {value: 0.10, estimate: "filled UHMW-PE grades claim ~30-40 % lower friction than virgin UHMW-PE (0.15)"}
    stiction_velocity_m_s: {value: 0.1, estimate: "as the thesis hard road (figure 33)"}
    friction_velocity_m_s: {value: 0.5, estimate: "as the thesis hard road (figure 33)"}
    impact:
      stiffness_n_per_m: {value: 1.0e7, estimate: "same contact stiffness as steel-clip-on-uhmwpe"}
      exponent: {value: 1.5, estimate: "Hertzian exponent"}
      max_damping_ns_per_m: {value: 100.0, estimate: "same as steel-clip-on-uhmwpe (restitution ~0.55)"}
      penetration_depth_mm: {value: 0.5, estimate: "same as steel-clip-on-uhmwpe"}
