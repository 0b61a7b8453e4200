import numpy as np
import pytest

from tire_eucb.vehicle.forces import aerodynamic_drag, body_forces, wheel_forces_in_body
from tire_eucb.vehicle.parameters import VehicleParameters
from tire_eucb.vehicle.wheels import Wheel, steer_angles, wheel_centre_velocities, wheel_kinematics

CAR = VehicleParameters(
    mass=1500.0, yaw_inertia=2700.0, l_f=1.2, l_r=1.5, track_front=1.6, track_rear=1.5,
    cg_height=0.55, wheel_radius_front=0.3, wheel_radius_rear=0.32, roll_stiffness_front_share=0.6,
    drag_area=0.6,
)  # fmt: skip
NO_STEER = steer_angles(0.0, 0.0)


def test_wheel_order_and_positions():
    assert [w.name for w in Wheel] == ["FL", "FR", "RL", "RR"]
    np.testing.assert_allclose(CAR.wheel_positions(), [[1.2, 0.8], [1.2, -0.8], [-1.5, 0.75], [-1.5, -0.75]])


def test_straight_free_rolling_has_no_slip():
    v = 20.0
    omega = v / CAR.wheel_radii()
    k = wheel_kinematics(CAR, v, 0.0, 0.0, NO_STEER, omega)
    np.testing.assert_allclose(k.vcx, v)
    np.testing.assert_allclose(k.kappa, 0.0, atol=1e-15)
    np.testing.assert_allclose(k.alpha, 0.0)
    np.testing.assert_allclose(k.sx, 0.0, atol=1e-15)


def test_straight_braking_slip():
    v = 20.0
    omega = 0.9 * v / CAR.wheel_radii()  # 10 % slower than free rolling
    k = wheel_kinematics(CAR, v, 0.0, 0.0, NO_STEER, omega)
    np.testing.assert_allclose(k.kappa, -0.1)
    np.testing.assert_allclose(k.sx, -0.1 / 0.9)  # S_x = kappa / (1 + kappa)


def test_slip_angle_offset_shifts_alpha_and_the_theoretical_slips_follow():
    """Braking 10 % at 20 m/s with 2 deg of slip, then the tyre's offset of 0.5 deg on top: by hand,
    S_x = kappa / (1 + kappa) and S_y = -tan(alpha) / (1 + kappa) (eqs 1-2) at the shifted alpha."""
    v, alpha, offset = 20.0, np.deg2rad(2.0), np.deg2rad(0.5)
    omega = 0.9 * v / CAR.wheel_radii()
    vy = v * np.tan(alpha)  # no yaw, no steer: every wheel centre at (v, vy)
    plain = wheel_kinematics(CAR, v, vy, 0.0, NO_STEER, omega)
    shifted = wheel_kinematics(CAR, v, vy, 0.0, NO_STEER, omega, alpha_offset=offset)
    np.testing.assert_allclose(plain.alpha, alpha)
    np.testing.assert_allclose(shifted.alpha, alpha + offset)
    np.testing.assert_allclose(shifted.kappa, -0.1)
    np.testing.assert_allclose(shifted.sx, -0.1 / 0.9)
    np.testing.assert_allclose(shifted.sy, -np.tan(alpha + offset) / 0.9)
    np.testing.assert_allclose(plain.sy, -np.tan(alpha) / 0.9)


def test_pure_yaw_on_the_spot():
    r = 0.5  # counter-clockwise: left wheels move backwards, right wheels forwards
    vcx, vcy = wheel_centre_velocities(CAR, 0.0, 0.0, r, NO_STEER)
    np.testing.assert_allclose(vcx, [-0.4, 0.4, -0.375, 0.375])
    np.testing.assert_allclose(vcy, [0.6, 0.6, -0.75, -0.75])  # front moves left, rear right


def test_steered_front_wheel_in_a_steady_turn():
    vx, r, delta = 15.0, 0.3, 0.05
    vcx, vcy = wheel_centre_velocities(CAR, vx, 0.0, r, steer_angles(delta, delta))
    vbx, vby = vx - r * 0.8, r * 1.2  # body-frame velocity of the FL wheel centre
    assert vcx[Wheel.FL] == pytest.approx(np.cos(delta) * vbx + np.sin(delta) * vby)
    assert vcy[Wheel.FL] == pytest.approx(np.cos(delta) * vby - np.sin(delta) * vbx)
    # with the wheel steered further left than its velocity, it slides right: alpha < 0 -> F_y > 0
    k = wheel_kinematics(CAR, vx, 0.0, r, steer_angles(delta, delta), np.full(4, vx / 0.3))
    assert k.alpha[Wheel.FL] == pytest.approx(np.arctan(vcy[Wheel.FL] / vcx[Wheel.FL]))
    assert k.alpha[Wheel.FL] < 0
    # rear wheel: velocity (vx - r y, -r l_r) -> sliding right as well
    assert k.alpha[Wheel.RL] == pytest.approx(np.arctan(-r * 1.5 / (vx - r * 0.75)))


def test_reverse_braking_gives_positive_kappa():
    v = -5.0
    omega = 0.8 * v / CAR.wheel_radii()
    k = wheel_kinematics(CAR, v, 0.0, 0.0, NO_STEER, omega)
    assert np.all(k.reverse)
    np.testing.assert_allclose(k.kappa, 0.2)


def test_kinematics_broadcast_over_a_leading_axis():
    vx = np.array([10.0, 20.0, 30.0])
    steer = steer_angles(np.array([0.0, 0.01, 0.02]), np.array([0.0, 0.01, 0.02]))
    k = wheel_kinematics(CAR, vx, 0.0, 0.1, steer, np.ones((3, 4)) * 50.0)
    assert k.kappa.shape == (3, 4)
    single = wheel_kinematics(CAR, 20.0, 0.0, 0.1, steer[1], np.ones(4) * 50.0)
    np.testing.assert_allclose(k.alpha[1], single.alpha)


def test_standstill_gives_zero_slip():
    k = wheel_kinematics(CAR, 0.0, 0.0, 0.0, NO_STEER, np.zeros(4))
    np.testing.assert_allclose(np.stack([k.kappa, k.alpha, k.sx, k.sy]), 0.0)


def test_ninety_degree_steer_turns_wheel_x_into_body_y():
    fx_b, fy_b = wheel_forces_in_body([1000.0, 0, 0, 0], [200.0, 0, 0, 0], steer_angles(np.pi / 2, 0.0))
    np.testing.assert_allclose(fx_b, [-200.0, 0, 0, 0], atol=1e-12)
    np.testing.assert_allclose(fy_b, [1000.0, 0, 0, 0])


def test_body_forces_and_yaw_moment():
    fx = np.array([100.0, 100.0, 0.0, 0.0])  # front drive
    fy = np.array([1000.0, 1000.0, 800.0, 800.0])  # cornering left
    total = body_forces(CAR, fx, fy, NO_STEER)
    assert total.fx == pytest.approx(200.0)
    assert total.fy == pytest.approx(3600.0)
    # M_z = l_f (front F_y) - l_r (rear F_y); the equal F_x left and right cancel
    assert total.mz == pytest.approx(1.2 * 2000.0 - 1.5 * 1600.0)
    # a left-side brake force turns the car left (F_x < 0 at y > 0 gives + M_z)
    brake = body_forces(CAR, [-500.0, 0, 0, 0], np.zeros(4), NO_STEER)
    assert brake.mz == pytest.approx(500.0 * 0.8)


def test_body_forces_broadcast():
    total = body_forces(CAR, np.ones((5, 4)), np.ones((5, 4)), steer_angles(np.zeros(5), np.zeros(5)))
    assert total.mz.shape == (5,)


def test_drag_opposes_motion():
    assert aerodynamic_drag(CAR, 30.0) == pytest.approx(-0.5 * 1.2 * 0.6 * 900.0)
    assert aerodynamic_drag(CAR, -10.0) > 0
