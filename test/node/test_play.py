"""A simulated bag played live with ``tire-eucb play``: the node's friction estimate converges on the truth."""

from __future__ import annotations

import subprocess
import sys

import yaml
from estimation.plain_settings import PLAIN_PARAMETERS

from tire_eucb.pipeline.parameters import read_params_file, write_params_file

from .harness import seconds, wait_until

SCENARIO = "brake_low_mu"  # straight braking at 0.25 g from t = 2 s on mu 0.3
TRUE_MU = 0.3


def _tire_eucb(*args: str, timeout: float) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "tire_eucb", *args], capture_output=True, text=True, timeout=timeout, check=False
    )


def test_friction_converges_on_a_simulated_bag_played_live(start_node, probe, tmp_path):
    bag = tmp_path / "bag"
    simulate = _tire_eucb("simulate", "--scenario", SCENARIO, "--duration", "6", "--out", str(bag), timeout=120.0)
    assert simulate.returncode == 0, simulate.stderr
    epoch = float(yaml.safe_load((bag / "simulation.yaml").read_text())["epoch"])
    # the simulator's own parameter file: its vehicle, and the EUCB tyre identified from its true tyre;
    # the filter before issue 18's rules (the node's live path is tested here: with the defaults the
    # excitation of this stop judged at the prior 0.7 stays below the threshold and the estimate at 0.7)
    params = tmp_path / "params.yaml"
    write_params_file(params, {**read_params_file(bag / "params.yaml"), **PLAIN_PARAMETERS})
    # reliable with a deep queue: on a busy machine a best-effort queue of 10 would lose messages
    node = start_node(
        params=params,
        ros_args=["-p", "use_sim_time:=true", "-p", "qos.reliable:=true", "-p", "qos.depth:=1000"],
    )
    probe.wait_for_node(warm_up=False)
    play = _tire_eucb(
        "play", str(bag), "--rate", "2", "--topics", "/joint_states", "/odom", "/imu", "--wait-for-subscribers", "20",
        timeout=60.0,
    )  # fmt: skip
    assert play.returncode == 0, play.stderr
    assert "played 1800 messages on 3 topics" in play.stderr
    wait_until(
        lambda: probe.friction and seconds(probe.friction[-1].header.stamp) > epoch + 5.9,
        10.0,
        "the friction estimate of the bag's end",
    )
    assert node.alive
    first, last = probe.friction[0], probe.friction[-1]
    assert abs(first.vector.x - TRUE_MU) > 0.3  # the filter's prior, a mid-range road
    assert abs(last.vector.x - TRUE_MU) < 0.06, last.vector.x
    status = probe.wait_status("friction estimator", lambda s: True, 5.0, "the estimator's status")
    assert float(status.values["mu_x std"]) < 0.05, status.values
    # /clock stopped at the bag's end: at sim time the inputs are still fresh (at wall time they are not)
    assert probe.status("input joint_states").level == "OK"
    # 600 wheel-speed messages in 6 s, all used but those before the first odom and imu
    probe.wait_status("tire forces", lambda s: int(s.values["published"]) >= 590, 5.0, "590 forces published")
    assert len(probe.forces["rr"]) >= 590


def test_play_a_missing_or_corrupt_bag_is_one_line_and_exit_2(tmp_path):
    corrupt = tmp_path / "corrupt"
    corrupt.mkdir()
    (corrupt / "metadata.yaml").write_text("rosbag2_bagfile_information: [\n")
    for bag in (tmp_path / "missing", corrupt):
        play = _tire_eucb("play", str(bag), timeout=30.0)
        assert play.returncode == 2, play.stderr
        lines = play.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("tire-eucb play: error:") and str(bag) in lines[0], play.stderr
