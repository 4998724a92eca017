# ODE world: integrator, contact model, air (rig/world). Facts: shared/spec/devices.md (ODE section).
# Each parameter: value, unit, min, max, description (linted by tests/params).
physics:
  step_s: {value: 0.001, unit: s, min: 0.0001, max: 0.01, description: fixed physics step (1 kHz)}
  gravity_m_s2: {value: 9.80665, unit: m/s^2, min: 0.0, max: 20.0, description: standard gravity along -z of the world frame}
  quickstep_iterations: {value: 30, unit: '1', min: 5, max: 200, description: iterations of dWorldQuickStep's SOR solver}
  contact_stiffness_n_m: {value: 200000.0, unit: N/m, min: 1000.0, max: 10000000.0, description: spring constant of one contact point (ERP/CFM from kp and kd)}
  contact_damping_n_s_m: {value: 2000.0, unit: N*s/m, min: 1.0, max: 100000.0, description: damper of one contact point}
  contact_surface_layer_m: {value: 0.0002, unit: m, min: 0.0, max: 0.01, description: allowed penetration before contacts push back (dWorldSetContactSurfaceLayer)}
  max_contacts_per_pair: {value: 4, unit: '1', min: 1, max: 16, description: contact points generated per colliding geom pair}
  air_density_kg_m3: {value: 1.2, unit: kg/m^3, min: 0.0, max: 1.5, description: air density for drag (desert afternoon)}
  ground_friction_mu: {value: 0.6, unit: '1', min: 0.0, max: 2.0, description: Coulomb friction of the ground plane (sand); arena files may override}
wind:
  steady_world_m_s: {value: [0.0, 0.0, 0.0], unit: m/s, description: steady wind vector in the world frame (x, y, z up); scenarios override}
  gust_std_horizontal_m_s: {value: 0.0, unit: m/s, min: 0.0, max: 5.0, description: standard deviation of each horizontal gust component (Ornstein-Uhlenbeck)}
  gust_std_vertical_m_s: {value: 0.0, unit: m/s, min: 0.0, max: 3.0, description: standard deviation of the vertical gust component}
  gust_correlation_time_s: {value: 3.0, unit: s, min: 0.05, max: 600.0, description: correlation time of the gust process}
  max_speed_m_s: {value: 9.0, unit: m/s, min: 0.0, max: 30.0, description: wind speed is clipped to this magnitude (MBZIRC gusts up to about 9 m/s)}
