"""A simulated drive as a rosbag2: the node's input topics plus the truth.

Topics (header stamps are the simulated time from the run's epoch; the bag's log times of the
sensor topics lag them by :data:`LOG_LATENCY`, as a recorder receives a message after it was
stamped, and in the order a node should take one instant's messages):

- ``/joint_states`` (sensor_msgs/JointState), 100 Hz: the four spin joints (position = spin
  angle, velocity = measured spin speed) and the two steer joints (position = measured steer
  angle, velocity = steer rate);
- ``/odom`` (nav_msgs/Odometry), 100 Hz, frame ``odom``, child ``base_link``: measured
  body-frame twist; pose = the true planar pose;
- ``/imu`` (sensor_msgs/Imu), 100 Hz: the ideal sensors' in frame ``base_link``, specific force
  x, y without gravity (z = 0) and yaw rate; the real car's (:mod:`tire_eucb.simulation.real_car_sensors`)
  in ``imu_link``, specific force with gravity (REP-145) and all three rates; orientation only if the
  sensor gives one (else ``orientation_covariance[0] = -1``);
- ``/tf_static`` (tf2_msgs/TFMessage), once at the start, with the real-car sensors unless told
  not to (the "mount unknown" case): base_link -> imu_link, the true mount rotation, the IMU at the
  origin of base_link; recorded with tf2's latched QoS (transient local, reliable, depth 1), so that
  ``ros2 bag play`` gives it to late subscribers;
- ``/truth/friction`` (geometry_msgs/Vector3Stamped), 100 Hz: x = mu_x, y = mu_y of the
  vehicle (:mod:`tire_eucb.simulation.run`: the load-weighted mean over the wheels);
- ``/truth/tire_forces/fl`` ... ``/rr`` (geometry_msgs/WrenchStamped), 100 Hz, frame
  ``wheel_fl`` ...: true F_x, F_y, F_z in the wheel frame.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from tire_eucb.bag.messages import (
    IMU,
    JOINT_STATE,
    ODOMETRY,
    TF_MESSAGE,
    VECTOR3_STAMPED,
    WRENCH_STAMPED,
    imu,
    joint_state,
    odometry,
    stamp_ns,
    tf_message,
    vector3_stamped,
    wrench_stamped,
)
from tire_eucb.bag.writer import BagWriter
from tire_eucb.pipeline.inputs import ImuInput, JointStateInput, OdometryInput
from tire_eucb.simulation.imu_model import BASE_FRAME, IMU_FRAME
from tire_eucb.simulation.run import SimulationResult
from tire_eucb.vehicle.wheels import WHEEL_NAMES

LOG_LATENCY = {"/imu": 1_000_000, "/odom": 2_000_000, "/joint_states": 5_000_000}
"""Log time minus header stamp per sensor topic [ns]: 1-5 ms of transport, IMU first and the wheel
speeds last, so that a node playing the bag computes each instant's forces from that instant's
IMU and odometry, as the replay (which takes messages in log-time order) does."""


def write_simulation_bag(result: SimulationResult, path: str | Path, tf_static: bool = True) -> None:
    """Write a run's sensor messages and truth to a new MCAP bag folder ``path`` (module docstring).

    ``tf_static``: write /tf_static when the run has the real-car sensors (False: the mount unknown).
    """
    truth = result.truth
    with BagWriter(path) as bag:
        if result.errors is not None and tf_static:
            x, y, z, w = result.errors.mount.as_quat()
            message = tf_message(result.epoch, BASE_FRAME, IMU_FRAME, (0.0, 0.0, 0.0), (x, y, z, w))
            bag.latch("/tf_static")
            bag.write("/tf_static", TF_MESSAGE, stamp_ns(result.epoch), message)
        for sample in result.samples:
            t = sample.stamp
            if isinstance(sample, JointStateInput):
                bag.write("/joint_states", JOINT_STATE, stamp_ns(t) + LOG_LATENCY["/joint_states"],
                          joint_state(t, sample.names, sample.positions, sample.velocities))  # fmt: skip
            elif isinstance(sample, OdometryInput):
                k = int(np.argmin(np.abs(truth.t - (t - result.epoch))))
                message = odometry(t, (sample.vx, sample.vy, 0.0), (0.0, 0.0, sample.yaw_rate),
                                   (truth.x[k], truth.y[k], 0.0), float(truth.yaw[k]))  # fmt: skip
                bag.write("/odom", ODOMETRY, stamp_ns(t) + LOG_LATENCY["/odom"], message)
            elif isinstance(sample, ImuInput):
                az = sample.az if math.isfinite(sample.az) else 0.0
                message = imu(t, (sample.ax, sample.ay, az), (sample.roll_rate, sample.pitch_rate, sample.yaw_rate),
                              sample.frame_id or BASE_FRAME, sample.orientation)  # fmt: skip
                bag.write("/imu", IMU, stamp_ns(t) + LOG_LATENCY["/imu"], message)
        for k, t_run in enumerate(truth.t):
            t = result.epoch + float(t_run)
            bag.write("/truth/friction", VECTOR3_STAMPED, stamp_ns(t), vector3_stamped(t, truth.mu_x[k], truth.mu_y[k]))
            for wheel, name in enumerate(WHEEL_NAMES):
                force = (truth.fx[k, wheel], truth.fy[k, wheel], truth.fz[k, wheel])
                bag.write(f"/truth/tire_forces/{name}", WRENCH_STAMPED, stamp_ns(t),
                          wrench_stamped(t, force, frame_id=f"wheel_{name}"))  # fmt: skip
