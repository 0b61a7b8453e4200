"""The pipeline on message sequences: outputs, checks, staleness, stamps, filter rate."""

import math
from dataclasses import replace

import numpy as np
import pytest
from estimation.driving import CAR, ROOT, manoeuvre, measure
from estimation.plain_settings import PLAIN_PARAMETERS

from tire_eucb.models.eucb import eucb
from tire_eucb.pipeline.config import pipeline_config
from tire_eucb.pipeline.inputs import ImuInput, JointStateInput, OdometryInput
from tire_eucb.pipeline.pipeline import Pipeline, StepResult
from tire_eucb.vehicle.parameters import GRAVITY

PAPER_TIRE = str(ROOT / "config" / "tires" / "paper_sim.yaml")  # the tyre driving.py measures with
WHEELS = ["wheel_fl_joint", "wheel_fr_joint", "wheel_rl_joint", "wheel_rr_joint"]
STEERS = ["steer_fl_joint", "steer_fr_joint"]
T0 = 1_700_000_000.0


def make_pipeline(**values):
    return Pipeline(pipeline_config({"tire_file": PAPER_TIRE, **values}))


def messages(t, mu=(1.0, 0.7)):
    """The three inputs of one instant of the weaving manoeuvre on friction ``mu``."""
    m = measure(*manoeuvre(t - T0), *mu)
    return (
        OdometryInput(t, m.vx, m.vy, m.yaw_rate),
        ImuInput(t, m.ax, m.ay, m.yaw_rate),
        JointStateInput(t, WHEELS + STEERS, [0.0] * 4 + list(m.steer), [*m.wheel_speeds, 0.0, 0.0]),
    )


def feed(pipeline, t0, t1, dt=0.01, mu=(1.0, 0.7)):
    results = []
    for k in range(round((t1 - t0) / dt)):
        for msg in messages(t0 + k * dt, mu):
            results.append(pipeline.process(msg))
    return results


def test_published_forces_explain_the_measured_accelerations():
    # starts at the truth, and without the tyre lag the synthetic data (steady-state tyres) do not have;
    # the forces alone, without issue 18's rules (the synthetic wheels have the exact radius)
    p = make_pipeline(
        **PLAIN_PARAMETERS,
        **{"estimator.initial_mu": 0.8, "estimator.relaxation_longitudinal": 0.0, "estimator.relaxation_lateral": 0.0},
    )
    results = [r for r in feed(p, T0, T0 + 1.0, mu=(0.8, 0.8)) if r.forces is not None]
    assert len(results) == 100 and p.forces_published == 100
    for r in results[::10]:
        f = r.forces
        assert f.fz.sum() == pytest.approx(CAR.mass * GRAVITY, rel=1e-12)
        m = measure(*manoeuvre(f.stamp - T0), 0.8, 0.8)
        # rotate the wheel forces into the body frame by the steer angles, independently of the package
        delta = np.array([m.steer[0], m.steer[1], 0.0, 0.0])
        fy_body = np.sum(f.fx * np.sin(delta) + f.fy * np.cos(delta))
        assert fy_body / CAR.mass == pytest.approx(m.ay, abs=0.05)  # the estimate is near, not at, the truth
        assert np.all(np.abs(f.kappa) < 0.1) and np.all(np.abs(f.alpha) < 0.15)


def test_forces_are_eucb_at_the_current_estimate():
    p = make_pipeline()
    mu = p.estimator.mu
    for r in feed(p, T0, T0 + 0.5):
        if r.forces is not None:  # computed before the message's filter step: with the estimate so far
            f = r.forces
            tire = replace(p.config.tire, mu_x=float(mu[0]), mu_y=float(mu[1]))
            fx, fy = eucb(tire, f.kappa, f.alpha, f.fz)  # from practical slips: another path than the pipeline's
            assert np.allclose(f.fx, fx, rtol=1e-9, atol=1e-6) and np.allclose(f.fy, fy, rtol=1e-9, atol=1e-6)
            mu = r.estimate.mu


def test_filter_runs_at_its_rate_in_input_time():
    p = make_pipeline(**{"estimator.rate": 50.0})
    results = feed(p, T0, T0 + 1.0)
    assert p.forces_published == 100
    assert sum(r.estimate is not None for r in results) == p.filter_steps == 50


def test_wheels_and_steering_in_separate_messages_sharing_a_stamp():
    p = make_pipeline()
    for k in range(20):
        odom, imu, joints = messages(T0 + 0.01 * k)
        p.process(odom)
        p.process(imu)
        steer = p.process(JointStateInput(joints.stamp, STEERS, joints.positions[4:], []))
        wheels = p.process(JointStateInput(joints.stamp, WHEELS, [], joints.velocities[:4]))
        assert steer.dropped is None and steer.forces is None
        assert wheels.dropped is None and wheels.forces is not None


@pytest.mark.parametrize(
    ("mutate", "reason"),
    [
        (lambda j: JointStateInput(j.stamp, j.names, j.positions, [math.nan, *j.velocities[1:]]),
         "non-finite wheel speed"),
        (lambda j: JointStateInput(j.stamp, j.names, j.positions, [math.inf, *j.velocities[1:]]),
         "non-finite wheel speed"),
        (lambda j: JointStateInput(j.stamp, j.names[1:], j.positions[1:], j.velocities[1:]), "wheel joints missing"),
        (lambda j: JointStateInput(j.stamp, j.names, j.positions, j.velocities[:3]),
         "velocity and name of different lengths"),
        (lambda j: JointStateInput(j.stamp, j.names, j.positions[:5], j.velocities),
         "position and name of different lengths"),
        (lambda j: JointStateInput(j.stamp, j.names, j.positions, [1e5, *j.velocities[1:]]),
         "implausible wheel speed"),
        (lambda j: JointStateInput(j.stamp - 0.5, j.names, j.positions, j.velocities), "out-of-order stamp"),
        (lambda j: JointStateInput(math.nan, j.names, j.positions, j.velocities), "non-finite stamp"),
    ],
)  # fmt: skip
def test_bad_joint_states_are_dropped_counted_and_the_next_good_one_used(mutate, reason):
    p = make_pipeline()
    feed(p, T0, T0 + 0.2)
    odom, imu, joints = messages(T0 + 0.2)
    p.process(odom)
    p.process(imu)
    result = p.process(mutate(joints))
    assert result.forces is None and result.dropped is not None and result.dropped.startswith(reason)
    assert sum(p.health(T0 + 0.2).inputs["joint_states"].dropped.values()) == 1
    assert p.process(joints).forces is not None


def test_joint_states_of_other_joints_are_ignored_and_counted_not_dropped():
    p = make_pipeline()
    feed(p, T0, T0 + 0.2)
    odom, imu, joints = messages(T0 + 0.2)
    p.process(odom)
    p.process(imu)
    arm = JointStateInput(T0 + 0.2, ["shoulder_joint", "elbow_joint"], [0.1, 0.2], [math.nan, 0.0])
    result = p.process(arm)  # another publisher on a shared topic; its NaN is none of our business
    assert result == StepResult()
    status = p.health(T0 + 0.2).inputs["joint_states"]
    assert status.ignored == 1 and not status.dropped and status.accepted == 20
    assert p.process(joints).forces is not None


@pytest.mark.parametrize(
    ("msg", "topic", "reason"),
    [
        (OdometryInput(T0 + 0.2, math.nan, 0.0, 0.0), "odom", "non-finite odom velocity"),
        (OdometryInput(T0 + 0.2, 20.0, 0.0, 50.0), "odom", "implausible odom yaw rate"),
        (OdometryInput(T0 + 0.2, -300.0, 0.0, 0.0), "odom", "implausible odom velocity"),
        (ImuInput(T0 + 0.2, 1.0, -math.inf, 0.0), "imu", "non-finite imu acceleration"),
        (ImuInput(T0 + 0.2, 100.0, 0.0, 0.0), "imu", "implausible imu acceleration"),
        (ImuInput(T0 + 0.1, 0.0, 0.0, 0.0), "imu", "out-of-order stamp"),
    ],
)
def test_bad_odometry_and_imu_are_dropped_and_counted(msg, topic, reason):
    p = make_pipeline()
    feed(p, T0, T0 + 0.2)
    result = p.process(msg)
    assert result.dropped is not None and result.dropped.startswith(reason)
    assert p.health(T0 + 0.2).inputs[topic].dropped == {reason: 1}


def test_a_stale_input_withholds_forces_and_they_resume_when_it_returns():
    p = make_pipeline()
    feed(p, T0, T0 + 0.5)
    withheld = []
    for k in range(50, 100):  # odom stops for 0.5 s
        t = T0 + 0.01 * k
        _, imu, joints = messages(t)
        p.process(imu)
        withheld.append(p.process(joints))
    assert all(r.forces is not None for r in withheld[:19])  # within the 0.2 s timeout
    assert all(r.forces is None and r.withheld.startswith("odom stale") for r in withheld[21:])
    status = p.health(T0 + 0.99).inputs["odom"]
    assert status.stale and status.age == pytest.approx(0.5, abs=0.011)
    resumed = feed(p, T0 + 1.0, T0 + 1.1)
    assert all(r.forces is not None for r in resumed[2::3])  # every third is a joint_states result
    assert not p.health(T0 + 1.1).inputs["odom"].stale
    assert p.health(T0 + 1.1).forces_withheld["odom stale"] == sum(r.forces is None for r in withheld)


def test_no_output_before_every_input_has_arrived():
    p = make_pipeline()
    odom, _, joints = messages(T0)
    assert p.process(joints).withheld == "no odom yet"
    p.process(odom)
    assert p.process(JointStateInput(T0 + 0.01, joints.names, joints.positions, joints.velocities)).withheld == (
        "no imu yet"
    )


def test_a_backwards_time_jump_resets_and_starts_again():
    p = make_pipeline(**{"estimator.initial_mu": 0.5})
    feed(p, T0, T0 + 1.5)
    assert p.filter_steps == 150
    moved = p.latest_estimate.mu
    odom, imu, joints = messages(T0)  # the bag loops back to its start
    first = p.process(odom)  # one message cannot tell a loop from a bad stamp: held
    assert first == StepResult(held=True) and p.resets == 0
    second = p.process(imu)  # it jumped with it: a loop
    assert second.reset and second.dropped is None and p.resets == 1
    assert p.latest_estimate is None and np.allclose(p.estimator.mu, 0.5)
    assert not np.allclose(moved, 0.5)
    assert p.process(joints).forces is not None  # the held odom was taken after the reset
    assert p.health(T0).inputs["odom"].accepted == 151  # counts stay
    assert not any(status.dropped for status in p.health(T0).inputs.values())


@pytest.mark.parametrize(
    ("topic", "stamp"),
    [("odom", 0.0), ("imu", T0 + 0.5 - 100.0), ("joint_states", T0 + 3600.0), ("odom", 2.0**31 - 1.0)],
)
def test_one_message_with_a_wild_stamp_is_dropped_alone_and_the_estimate_kept(topic, stamp):
    """The estimate goes on from where it was (not restarted): judged on the filter without issue 18's rules,
    whose moves in 0.5 s of this manoeuvre are small (with them mu_x runs from 0.75 to 1.17, the truth 1.0)."""
    p = make_pipeline(**PLAIN_PARAMETERS, **{"estimator.initial_mu": 0.5})
    feed(p, T0, T0 + 0.5)
    before = p.estimator.mu.copy()
    odom, imu, joints = messages(T0 + 0.5)
    bad = {"odom": odom, "imu": imu, "joint_states": joints}[topic]
    assert p.process(replace(bad, stamp=stamp)).held
    results = feed(p, T0 + 0.5, T0 + 1.0)
    assert p.resets == 0
    # the next message (feed gives odom first) continues the inputs' time: the held one was the outlier
    assert results[0].discarded[0] == topic and "none of them followed it" in results[0].discarded[1]
    assert sum(r.forces is not None for r in results) == 50  # no output lost after it
    dropped = p.health(T0 + 1.0).inputs[topic].dropped
    assert dropped == {"stamp jumped away from the other inputs and none of them followed it": 1}
    assert not np.allclose(p.estimator.mu, 0.5) and np.abs(p.estimator.mu - before).max() < 0.3


@pytest.mark.parametrize("burst", [1, 2, 3])
def test_a_second_publisher_on_another_clock_is_dropped_and_the_filter_runs(burst):
    p = make_pipeline()
    results = []
    for k in range(100):  # odom from a second source, stamped 100 s behind, after each good one
        t = T0 + 0.01 * k
        odom, imu, joints = messages(t)
        results.append(p.process(odom))
        results += [p.process(replace(odom, stamp=t - 100.0 + 1e-3 * i)) for i in range(burst)]  # agree, same input
        results += [p.process(imu), p.process(joints)]
    assert p.resets == 0 and p.filter_steps == 100 and p.forces_published == 100
    status = p.health(T0 + 1.0).inputs["odom"]
    assert status.accepted == 100 and sum(status.dropped.values()) == 100 * burst  # each shown up by the next imu
    assert all(r.discarded[0] == "odom" for r in results if r.discarded)


def test_a_wild_stamp_repeated_on_one_input_is_dropped_not_taken_for_a_jump():
    p = make_pipeline(**{"estimator.initial_mu": 0.5})
    feed(p, T0, T0 + 0.5)
    odom, _, _ = messages(T0 + 0.5)
    assert p.process(replace(odom, stamp=0.0)).held
    assert p.process(replace(odom, stamp=0.0)).held  # the same input again proves nothing
    results = feed(p, T0 + 0.5, T0 + 0.6)
    assert p.resets == 0 and results[0].discarded[0] == "odom"
    assert sum(p.health(T0 + 0.6).inputs["odom"].dropped.values()) == 2


def test_a_message_held_when_the_input_ends_is_counted_as_dropped():
    p = make_pipeline()
    feed(p, T0, T0 + 0.2)
    odom, _, _ = messages(T0 + 0.2)
    assert p.process(replace(odom, stamp=0.0)).held
    p.end_of_input()
    status = p.health(T0 + 0.2).inputs["odom"]
    assert status.accepted == 20 and sum(status.dropped.values()) == 1


def test_a_pause_in_the_stamps_is_taken_without_a_reset():
    p = make_pipeline(**{"estimator.initial_mu": 0.5})
    feed(p, T0, T0 + 0.5)
    mu = p.estimator.mu.copy()
    results = feed(p, T0 + 5.0, T0 + 5.5)  # the recording paused for 4.5 s
    assert results[0].held and not any(r.reset for r in results) and p.resets == 0
    assert sum(r.forces is not None for r in results) == 50
    assert not any(status.dropped for status in p.health(T0 + 5.5).inputs.values())
    assert np.abs(p.estimator.mu - mu).max() < 0.3  # continued, not restarted from 0.5


def test_reconfigure_takes_effect_and_restarts_the_filter():
    p = make_pipeline()
    feed(p, T0, T0 + 0.3)
    before = feed(p, T0 + 0.3, T0 + 0.31)[-1].forces
    p.reconfigure(pipeline_config({"tire_file": PAPER_TIRE, "estimator.initial_mu": 1.0, "vehicle.mass": 3000.0}))
    after = feed(p, T0 + 0.31, T0 + 0.32)[-1].forces
    assert p.resets == 1
    assert after.fz.sum() == pytest.approx(3000.0 * GRAVITY) and before.fz.sum() == pytest.approx(1500.0 * GRAVITY)


def test_filter_keeps_its_rate_with_jittered_epoch_stamps():
    p = make_pipeline()  # 100 Hz filter on 100 Hz wheel speeds
    rng = np.random.default_rng(1)
    for k in range(200):
        t = T0 + 0.01 * k + rng.uniform(-2e-6, 2e-6)  # microsecond clock jitter
        for msg in messages(t):
            p.process(msg)
    assert p.filter_steps == p.forces_published == 200


def test_odometry_is_moved_to_the_wheel_speed_stamp():
    p = make_pipeline()
    braking = ImuInput(T0, -5.0, 0.0, 0.0)  # straight braking at 5 m/s^2
    p.process(OdometryInput(T0 - 0.02, 20.0, 0.0, 0.0))  # odometry 20 ms older than the wheel speeds
    p.process(braking)
    radius = CAR.wheel_radius_front
    rolling = 19.9 / radius  # the wheels roll freely at the speed the car has slowed to: 20 - 5 * 0.02
    result = p.process(JointStateInput(T0, WHEELS + STEERS, [0.0] * 6, [rolling] * 4 + [0.0, 0.0]))
    # unmoved odometry would give kappa = -0.1 / 20 = -5e-3; float stamps near 1.7e9 s are good to 0.24 us
    assert np.allclose(result.forces.kappa, 0.0, atol=1e-6)


def test_a_bad_message_with_an_old_stamp_does_not_reset():
    p = make_pipeline()
    feed(p, T0, T0 + 1.5)
    result = p.process(OdometryInput(T0, math.nan, 0.0, 0.0))  # 1.5 s back, but unusable anyway
    assert result.dropped.startswith("non-finite odom velocity") and not result.reset and p.resets == 0
