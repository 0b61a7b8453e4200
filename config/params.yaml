# Parameters of tire_eucb_node, read by the node (--ros-args --params-file config/params.yaml)
# and by `tire-eucb replay --params`, so that live and replay run on the same configuration.
# Every parameter is declared with this description and range; a runtime change
# (ros2 param set) that is out of range or inconsistent is refused with its reason and
# the old value stays. The values below are the defaults: a mid-size passenger car on
# the tyre identified from the shipped MF 6.1 file. Units are SI.
tire_eucb_node:
  ros__parameters:
    # Tyre: an EUCB tyre YAML (keys in README, "Tyre files"). A relative path is
    # taken from this file's folder; empty means the shipped config/tires/mf61_eucb.yaml.
    # All four tyres are alike. A valid change takes effect at once (the filter restarts).
    tire_file: ""
    calibration_file: ""          # learned calibration (doc/calibration_states.md): read at start, written on a clean stop
    # Tyre model of the published forces and of the filter's measurement function:
    # eucb (the paper's model, eq 28), daucb (eq 29) or dugoff (eqs 48-51), for comparison.
    force_model: eucb

    joints:
      # Spin joints in joint_states, in the order FL, FR, RL, RR; `velocity` is read [rad/s],
      # positive rolling forward.
      wheels: [wheel_fl_joint, wheel_fr_joint, wheel_rl_joint, wheel_rr_joint]
      # Road-wheel steer joints, FL and FR; `position` is read [rad, left positive]. They may
      # come in the same joint_states message as the wheels or in their own.
      steer: [steer_fl_joint, steer_fr_joint]

    frames:
      # header.frame_id of tire_forces/fl, fr, rl, rr: each force is in its wheel's frame
      # (x along the wheel heading, y left, z up).
      wheels: [wheel_fl, wheel_fr, wheel_rl, wheel_rr]
      # The vehicle's base frame (REP-103: x forward, y left, z up): the imu's specific force
      # and angular velocity are rotated from their header.frame_id into it (doc/imu_frames.md).
      base: base_link

    # Where the IMU sits. Its samples are rotated from header.frame_id into frames.base: none
    # for frames.base or an empty frame_id; by /tf_static (frames.base -> frame_id) when the
    # bag or the live system has it; else, for the frame named here, by the mount rotation;
    # any other frame_id is used unrotated and reported in /diagnostics ("imu frame").
    imu:
      frame: imu_link             # the frame_id the mount rotation describes
      mount_roll: 0.0             # rad, frames.base -> imu.frame as static_transform_publisher's
      mount_pitch: 0.0            # rad   --roll --pitch --yaw: v_base = Rz(yaw) Ry(pitch) Rx(roll) v_imu
      mount_yaw: 0.0              # rad
      grade_time: 2.0             # s, grade estimate (odometry dv/dt against the specific force) that
                                  # takes gravity out of the velocity propagation; 0: none
      level_time: 0.0             # s, straight steady driving averaged to estimate the residual mount
                                  # roll and pitch (needs gravity in the IMU); 0: not estimated

    # Vehicle geometry and inertia (config/vehicles/passenger_car.yaml explains the values).
    vehicle:
      mass: 1500.0                    # kg, total, with driver
      yaw_inertia: 2700.0             # kg m^2, about the CG
      l_f: 1.2                        # m, CG to front axle
      l_r: 1.5                        # m, CG to rear axle
      track_front: 1.55               # m
      track_rear: 1.55                # m
      cg_height: 0.55                 # m, above the ground: sets the load transfer
      wheel_radius_front: 0.31        # m, effective rolling radius R_e (slip ratio, eq 2)
      wheel_radius_rear: 0.31         # m
      roll_stiffness_front_share: 0.6 # -, front axle's share of the lateral load transfer
      drag_area: 0.64                 # m^2, C_d A; 0 neglects drag

    # Friction estimator (unscented Kalman filter, README "Friction estimation").
    estimator:
      rate: 100.0                 # Hz of input time; one filter step per wheel-speed message at most
      mu_random_walk: 0.1         # 1/sqrt(s), process noise: mu may drift by 0.1 in 1 s
      ax_std: 0.3                 # m/s^2, accelerometer noise plus model error (10 % of 0.3 g)
      ay_std: 0.3                 # m/s^2, likewise
      mu_min: 0.05                # -, lower bound of the estimate: polished wet ice
      mu_max: 1.5                 # -, upper bound: road tyres stay below about 1.3
      initial_mu: 0.0             # -, start value; 0 takes the mid-range prior 0.7 (wet 0.4 .. dry 1.0)
      initial_std: 0.3            # -, start standard deviation and the cap it grows back to
      mu_correlation: 0.8         # -, one road lowers mu_x and mu_y together; the tyre sets their ratio
      gate_probability: 0.999     # -, chi-square gate: one step in 1000 of a consistent filter gated
      gate_accept_after: 10       # gated steps in a row (0.1 s at 100 Hz) taken as a real change
      excitation_threshold: 1.0   # sensitivity below which mu is frozen, not updated
      vx_std: 0.02                # m/s, odometry velocity noise (a GNSS-aided INS), propagated into R
      vy_std: 0.02                # m/s, likewise: 1 mrad of every slip angle at 20 m/s
      velocity_correlation: 1.0   # s, the INS velocity error wanders: estimated as two extra states; 0: white
      yaw_rate_std: 0.002         # rad/s, gyro noise, propagated into R
      wheel_speed_std: 0.15       # rad/s, ABS/CAN wheel speeds: jitter and quantisation (2-3x a sensor's own), into R
      force_model_error: 0.05     # -, EUCB differs from a real tyre by ~5 % of the force below the peak
      relaxation_longitudinal: 0.15 # m, tyre lag in the filter's force prediction (Pacejka 2012 sec. 7.2)
      relaxation_lateral: 0.4     # m; 0 turns the lag off
      standstill_speed: 1.0       # m/s, no update below: slips and steady-state tyre invalid
      per_axle: false             # one (mu_x, mu_y) per axle (4 states) instead of one for the car
      # Honest friction (doc/honest_friction.md): no report below the friction the car uses, no evidence from a low estimate
      demonstrated_friction_memory: 1.5 # s, lower bound from the friction the car uses, held this long; 0: off
      demonstrated_friction_margin: 0.5 # m/s^2, allowance for vibration and bias taken off before that bound
      excitation_at_prior: true   # judge excitation at max(estimate, prior 0.7): a low estimate is no evidence
      model_error_correlation: 0.1 # s, the force model's error correlated this long inflates its R; 0: white
      innovation_window: 2.0      # s, R raised to match the innovations over this window; 0: fixed R
      per_side: false             # one (mu_x, mu_y) per side (left FL, RL; right FR, RR): split friction
      yaw_acceleration_channel: true # the gyro's derivative as a third channel: the yaw balance (for per_side)
      # calibration states (doc/calibration_states.md): learned where friction is not observable
      calibration_hold: true      # hold the calibration states while friction is observed (false: a road of known friction)
      calibrate_radius: true      # a rolling-radius scale per axle (a slip offset), also from free rolling
      radius_scale_std: 0.015     # -, prior: CAN wheel speeds are off by about 1 %
      radius_scale_random_walk: 0.0001 # 1/sqrt(s)
      calibrate_stiffness: false  # slip-stiffness scales k_x, k_y per axle (off: on real-car data they run to their bounds)
      stiffness_scale_std: 0.3    # -, prior: a real tyre's stiffness is known to about 30 %
      stiffness_scale_random_walk: 0.001 # 1/sqrt(s)
      calibrate_accel_bias: false # accelerometer biases b_x, b_y (off: on real-car data they trade with the radius scales)
      accel_bias_std: 0.5         # m/s^2, prior
      accel_bias_random_walk: 0.01 # m/s^2/sqrt(s)
      calibrate_steer_offset: true # an offset of the front road-wheel angles
      steer_offset_std: 0.0175    # rad, prior: 1 degree
      steer_offset_random_walk: 0.00001 # rad/sqrt(s)

    # Input time without a message after which an input is stale: the outputs that
    # depend on it stop and /diagnostics reports it; they resume when data returns.
    timeouts:
      joint_states: 0.1           # s, ten periods at 100 Hz
      odom: 0.2                   # s, ten periods at 50 Hz
      imu: 0.1                    # s

    # Plausibility limits: a message beyond one is dropped with a throttled warning and
    # counted in /diagnostics (a sensor fault or a unit error, not a driving state).
    limits:
      max_speed: 100.0            # m/s, |v_x|, |v_y| of odom
      max_yaw_rate: 5.0           # rad/s
      max_acceleration: 50.0      # m/s^2, |a_x|, |a_y| of the imu (5 g)
      max_wheel_speed: 500.0      # rad/s (560 km/h on a 0.31 m tyre)
      max_steer: 1.0              # rad, road-wheel angle

    # A stamp further than this from the inputs' time (back or forward) is a jump. It is
    # taken when a message of another input follows it (back: a bag loop or a restarted
    # simulator, and the filter and latest values are reset); otherwise it was a bad stamp,
    # and only that message is dropped. A smaller step back is an out-of-order message and is
    # dropped. Must exceed every timeout.
    time_jump: 1.0                # s

    qos:
      reliable: false             # false: sensor-data QoS (best effort); true: reliable
      depth: 10                   # subscription queue depth

    diagnostics:
      period: 1.0                 # s between /diagnostics messages
      warn_throttle: 5.0          # s between two warnings of the same kind
      # The node's intake: an input message lost before its callback (a queue of qos.depth
      # overrun), or one that waited longer than late_after, is counted; the intake status is
      # WARN when more than lost_share of an input's messages in a period were lost or late.
      late_after: 0.05            # s from reception to callback
      lost_share: 0.01            # of an input's messages in one diagnostics period
