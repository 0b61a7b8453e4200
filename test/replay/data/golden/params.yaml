tire_eucb_node:
  ros__parameters:
    tire_file: tire.yaml
    calibration_file: ''
    force_model: eucb
    joints:
      wheels:
      - wheel_fl_joint
      - wheel_fr_joint
      - wheel_rl_joint
      - wheel_rr_joint
      steer:
      - steer_fl_joint
      - steer_fr_joint
    frames:
      wheels:
      - wheel_fl
      - wheel_fr
      - wheel_rl
      - wheel_rr
      base: base_link
    imu:
      frame: imu_link
      mount_roll: 0.0
      mount_pitch: 0.0
      mount_yaw: 0.0
      grade_time: 2.0
      level_time: 0.0
    vehicle:
      mass: 1500.0
      yaw_inertia: 2700.0
      l_f: 1.2
      l_r: 1.5
      track_front: 1.55
      track_rear: 1.55
      cg_height: 0.55
      wheel_radius_front: 0.31008801459451457
      wheel_radius_rear: 0.31009086647508566
      roll_stiffness_front_share: 0.6
      drag_area: 0.64
    estimator:
      rate: 100.0
      mu_random_walk: 0.1
      ax_std: 0.3
      ay_std: 0.3
      mu_min: 0.05
      mu_max: 1.5
      initial_mu: 0.0
      initial_std: 0.3
      mu_correlation: 0.8
      gate_probability: 0.999
      gate_accept_after: 10
      excitation_threshold: 1.0
      vx_std: 0.02
      vy_std: 0.02
      velocity_correlation: 1.0
      yaw_rate_std: 0.002
      wheel_speed_std: 0.15
      force_model_error: 0.05
      relaxation_longitudinal: 0.15
      relaxation_lateral: 0.4
      standstill_speed: 1.0
      per_axle: false
      demonstrated_friction_memory: 1.5
      demonstrated_friction_margin: 0.5
      excitation_at_prior: true
      model_error_correlation: 0.1
      innovation_window: 2.0
      per_side: false
      yaw_acceleration_channel: true
      calibration_hold: true
      calibrate_radius: true
      radius_scale_std: 0.015
      radius_scale_random_walk: 0.0001
      calibrate_stiffness: false
      stiffness_scale_std: 0.3
      stiffness_scale_random_walk: 0.001
      calibrate_accel_bias: false
      accel_bias_std: 0.5
      accel_bias_random_walk: 0.01
      calibrate_steer_offset: true
      steer_offset_std: 0.0175
      steer_offset_random_walk: 1.0e-05
    timeouts:
      joint_states: 0.1
      odom: 0.2
      imu: 0.1
    limits:
      max_speed: 100.0
      max_yaw_rate: 5.0
      max_acceleration: 50.0
      max_wheel_speed: 500.0
      max_steer: 1.0
    time_jump: 1.0
    qos:
      reliable: false
      depth: 10
    diagnostics:
      period: 1.0
      warn_throttle: 5.0
      late_after: 0.05
      lost_share: 0.01
