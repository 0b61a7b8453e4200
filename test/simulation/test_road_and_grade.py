"""Grade and bank in the plant: gravity along the road (REP-103 signs), the load on a slope, roads from curvature."""

import math

import numpy as np
import pytest

from tire_eucb.simulation.driver import speed_hold
from tire_eucb.simulation.road import LaneChange, RoadSlope, Segment, curvature_road, gravity_in_road
from tire_eucb.simulation.run import default_tire, default_vehicle, simulate
from tire_eucb.simulation.scenarios import SCENARIOS, Scenario
from tire_eucb.simulation.truth_tire import TruthTire
from tire_eucb.simulation.vehicle_dynamics import Actuation, Plant, free_rolling_state
from tire_eucb.vehicle.parameters import GRAVITY

CAR = default_vehicle()
ONE = np.ones(4)
GRADE = math.atan(0.04)


def test_gravity_pulls_back_uphill_and_to_the_low_side():
    gx, gy, gz = gravity_in_road(RoadSlope(grade=GRADE))
    assert gx == pytest.approx(-GRAVITY * 0.04 / math.hypot(1.0, 0.04))
    assert gy == 0.0 and gz < 0.0
    _, gy, gz = gravity_in_road(RoadSlope(bank=math.radians(3.0)))  # left side up
    assert gy == pytest.approx(-GRAVITY * math.sin(math.radians(3.0)))
    assert math.hypot(*gravity_in_road(RoadSlope(GRADE, 0.05))) == pytest.approx(GRAVITY)


def test_coasting_uphill_loses_g_sin_theta_more_speed():
    """Over 1 s, on the car's equivalent mass ``m + 4 J / R^2`` (the wheels spin down too; Gillespie 1992 ch. 2)."""
    plant = Plant(CAR, TruthTire(default_tire()))
    equivalent = CAR.mass + 4.0 * plant.chassis.spin_inertia / CAR.wheel_radius_front**2
    coast = Actuation(0.0, np.zeros(4), np.zeros(4))
    speeds = []
    for slope in (RoadSlope(), RoadSlope(grade=GRADE)):
        state = free_rolling_state(CAR, 20.0)
        for _ in range(1000):
            plant.step(state, coast, ONE, ONE, slope)
        speeds.append(state.vx)
    assert speeds[0] - speeds[1] == pytest.approx(CAR.weight * math.sin(GRADE) / equivalent * 1.0, rel=0.01)


def test_on_a_slope_the_loads_sum_to_the_weight_normal_to_the_road():
    plant = Plant(CAR, TruthTire(default_tire()))
    bank = math.radians(3.0)  # left side up
    out = plant.step(free_rolling_state(CAR, 20.0), Actuation(0.0, np.zeros(4), np.zeros(4)), ONE, ONE,
                     RoadSlope(GRADE, bank))  # fmt: skip
    assert out.fz.sum() == pytest.approx(CAR.weight * math.cos(GRADE) * math.cos(bank), rel=1e-12)
    assert out.az == pytest.approx(GRAVITY * math.cos(GRADE) * math.cos(bank), rel=1e-12)


def _straight(grade: float) -> Scenario:
    return Scenario(
        name="straight",
        description="",
        duration=8.0,
        initial_speed=20.0,
        path=lambda x: 0.0,
        acceleration=speed_hold(lambda t: 20.0),
        friction=lambda t: np.full(4, 0.9),
        slope=lambda x: RoadSlope(grade=grade),
    )


def test_at_constant_speed_up_a_grade_the_tyres_carry_m_g_sin_theta():
    flat, hill = (simulate(_straight(g), 0).truth for g in (0.0, GRADE))
    late = flat.t > 6.0
    assert np.all(np.abs(hill.vx[late] - 20.0) < 0.05)  # the driver holds the speed (grade fed forward)
    extra = hill.fx[late].sum(axis=1).mean() - flat.fx[late].sum(axis=1).mean()
    assert extra == pytest.approx(CAR.mass * GRAVITY * math.sin(GRADE), rel=0.03)
    assert hill.grade[late] == pytest.approx(GRADE)


def test_curvature_road_turns_banks_and_changes_lane_as_specified():
    road = curvature_road(
        [Segment(200.0), Segment(300.0, 1.0 / 400.0), Segment(400.0)],
        transition=50.0,
        grade=lambda s: np.zeros_like(s),
        bank_per_curvature=math.radians(3.0) * 400.0,
        lane_changes=[LaneChange(50.0, 80.0, 3.5)],
    )
    assert road.path(140.0) == pytest.approx(3.5, abs=0.01)  # after the lane change, before the curve
    assert road.slope(350.0).bank == pytest.approx(-math.radians(3.0), rel=1e-3)  # a left curve: high on the right
    assert road.slope(100.0).bank == 0.0
    assert road.path(800.0) > 100.0  # the 0.75 rad curve has taken the road to the left


@pytest.mark.parametrize("name", ["dry_cruise", "mixed_drive", "mixed_drive_split"])
def test_realistic_scenarios_have_their_documented_roads(name):
    scenario = SCENARIOS[name]
    x = np.linspace(0.0, 2000.0 if name == "dry_cruise" else 1000.0, 4001)
    slopes = [scenario.slope(float(v)) for v in x]
    grade = np.tan([s.grade for s in slopes]) * 100.0
    bank = np.degrees([s.bank for s in slopes])
    top = 4.0 if name == "dry_cruise" else 2.0
    assert grade.max() == pytest.approx(top, rel=0.01) and grade.min() == pytest.approx(-top, rel=0.01)
    assert 2.0 < np.abs(bank).max() < 3.5
    assert scenario.friction(0.0) == pytest.approx(0.95)
    if name != "dry_cruise":
        wet = scenario.friction(scenario.step_time + 1.0)
        assert wet == pytest.approx([0.5, 0.95, 0.5, 0.95] if name.endswith("split") else 0.5)
