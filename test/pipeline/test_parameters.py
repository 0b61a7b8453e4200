"""Parameter declarations, the parameter file and the configuration built from them."""

from pathlib import Path

import pytest
import yaml

from tire_eucb.errors import ParameterError
from tire_eucb.pipeline.config import pipeline_config
from tire_eucb.pipeline.parameters import PARAMETERS, SPECS, defaults, read_params_file, write_params_file
from tire_eucb.vehicle.parameters import load_vehicle

ROOT = Path(__file__).resolve().parents[2]
PAPER_TIRE = str(ROOT / "config" / "tires" / "paper_sim.yaml")


def test_shipped_params_file_holds_every_parameter_at_its_default():
    tree = yaml.safe_load((ROOT / "config" / "params.yaml").read_text())["tire_eucb_node"]["ros__parameters"]

    def leaves(node, prefix=""):
        for key, value in node.items():
            if isinstance(value, dict):
                yield from leaves(value, f"{prefix}{key}.")
            else:
                yield f"{prefix}{key}", value

    found = dict(leaves(tree))
    assert set(found) == set(SPECS)
    for name, value in found.items():
        default = SPECS[name].default
        assert (tuple(value) if isinstance(value, list) else value) == default, name


def test_default_vehicle_parameters_are_the_documented_car():
    car = load_vehicle(ROOT / "config" / "vehicles" / "passenger_car.yaml")
    for name, value in defaults().items():
        if name.startswith("vehicle."):
            assert getattr(car, name.removeprefix("vehicle.")) == value, name


def test_every_parameter_has_a_description_and_numbers_a_range_holding_the_default():
    for spec in PARAMETERS:
        assert spec.description
        if isinstance(spec.default, (int, float)) and not isinstance(spec.default, bool):
            assert spec.minimum is not None and spec.maximum is not None, spec.name
            assert spec.minimum <= spec.default <= spec.maximum, spec.name


@pytest.mark.parametrize(
    ("name", "value", "expected"),
    [
        ("vehicle.mass", -1.0, "'vehicle.mass' must be in"),
        ("vehicle.mass", "heavy", "'vehicle.mass' must be a number"),
        ("estimator.gate_accept_after", 2.5, "must be an integer"),
        ("estimator.per_axle", 1, "must be true or false"),
        ("joints.wheels", ["a", "b"], "must hold 4 names"),
        ("joints.steer", ["a", "a"], "must not repeat"),
        ("force_model", "magic", "must be one of eucb, daucb, dugoff"),
        ("timeouts.odom", float("nan"), "must be finite"),
        ("no.such", 1.0, "unknown parameter 'no.such'"),
    ],
)
def test_bad_values_are_refused_with_the_parameter_named(name, value, expected):
    with pytest.raises(ParameterError, match=expected):
        pipeline_config({name: value, "tire_file": PAPER_TIRE})


def test_inconsistent_values_and_bad_tire_file_name_the_parameter(tmp_path):
    with pytest.raises(ParameterError, match=r"'estimator.mu_max' must be > mu_min"):
        pipeline_config({"estimator.mu_min": 0.9, "estimator.mu_max": 0.5, "tire_file": PAPER_TIRE})
    with pytest.raises(ParameterError, match=r"parameter 'tire_file'.*cannot read"):
        pipeline_config({"tire_file": str(tmp_path / "missing.yaml")})
    bad = tmp_path / "bad.yaml"
    bad.write_text("kx: -1\nky: 1\nmu_x: 1\nmu_y: 1\nfz_nominal: 1\n")
    with pytest.raises(ParameterError, match=r"parameter 'tire_file'.*kx"):
        pipeline_config({"tire_file": str(bad)})


def test_int_for_float_and_initial_mu_zero_means_the_tyre_file():
    config = pipeline_config({"vehicle.mass": 1200, "tire_file": PAPER_TIRE})
    assert config.vehicle.mass == 1200.0
    assert config.settings.initial_mu is None
    assert pipeline_config({"estimator.initial_mu": 0.8, "tire_file": PAPER_TIRE}).settings.initial_mu == 0.8


def test_a_parameter_file_with_an_integer_for_a_double_is_refused_as_the_node_refuses_it(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text("tire_eucb_node:\n  ros__parameters:\n    vehicle:\n      mass: 1500\n")
    with pytest.raises(ParameterError, match=r"'vehicle.mass' is the integer 1500.*write 1500.0") as info:
        read_params_file(path)
    assert str(path) in str(info.value)
    path.write_text("tire_eucb_node:\n  ros__parameters:\n    vehicle: {mass: 1500.0}\n    qos: {depth: 50}\n")
    values = read_params_file(path)
    assert values["vehicle.mass"] == 1500.0 and values["qos.depth"] == 50


def test_time_jump_must_exceed_every_timeout():
    with pytest.raises(ParameterError, match=r"'time_jump' \(0.5\) must exceed every input timeout.*timeouts.odom"):
        pipeline_config({"time_jump": 0.5, "timeouts.odom": 0.8, "tire_file": PAPER_TIRE})
    assert pipeline_config({"time_jump": 0.9, "timeouts.odom": 0.8, "tire_file": PAPER_TIRE}).time_jump == 0.9


def test_write_then_read_round_trip_with_relative_tire_file(tmp_path):
    (tmp_path / "tire.yaml").write_text(Path(PAPER_TIRE).read_text())
    write_params_file(tmp_path / "params.yaml", {"tire_file": "tire.yaml", "vehicle.mass": 1234.5})
    values = read_params_file(tmp_path / "params.yaml")
    assert values["tire_file"] == str((tmp_path / "tire.yaml").resolve())
    assert values["vehicle.mass"] == 1234.5
    assert pipeline_config(values).tire.kx == pipeline_config({"tire_file": PAPER_TIRE}).tire.kx


def test_wildcard_section_is_overridden_by_the_node_section(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text(
        "/**:\n  ros__parameters:\n    use_sim_time: true\n    vehicle: {mass: 1000.0, l_f: 1.0}\n"
        "tire_eucb_node:\n  ros__parameters:\n    vehicle.mass: 2000.0\n"
    )
    values = read_params_file(path)
    assert values["vehicle.mass"] == 2000.0 and values["vehicle.l_f"] == 1.0


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("[1, 2]\n", "expected a mapping"),
        ("other_node:\n  ros__parameters: {}\n", "no section 'tire_eucb_node'"),
        ("tire_eucb_node:\n  params: {}\n", "no ros__parameters"),
        ("tire_eucb_node:\n  ros__parameters:\n    vehicle:\n      mass: [\n", "not valid YAML"),
        ("tire_eucb_node:\n  ros__parameters:\n    vehicle:\n      mas: 1.0\n", "unknown parameter 'vehicle.mas'"),
    ],
)
def test_bad_params_files_name_the_file(tmp_path, text, expected):
    path = tmp_path / "p.yaml"
    path.write_text(text)
    with pytest.raises(ParameterError, match=expected) as err:
        read_params_file(path)
    assert str(path) in str(err.value)
