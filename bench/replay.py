"""Replay benchmark: real-time factor of ``tire-eucb replay`` next to the raw rosbags read rate, and peak memory.

The bag is a synthetic 100 Hz four-wheel drive (joint_states and imu at 100 Hz,
odom at 50 Hz, no truth topics: what a real car's bag holds), weaving and
surging so that the filter updates, written in time order straight to MCAP so
that even the one-hour bag is written in bounded memory. Measured in the same
run on the same bag:

- ``raw``: rosbags read plus ``deserialize_cdr`` of every message, nothing else;
- the same read with the replay's own decoder of the inputs (:mod:`tire_eucb.bag.input_cdr`);
- ``replay``: :func:`tire_eucb.replay.run.replay_bag` (read, pipeline with the UKF at
  100 Hz, results.mcap, CSVs, summary and report);
- ``replay`` with the filter at 1 Hz instead of 100 Hz: the rest of the replay (reading, forces,
  writing, report), so that the filter's share is the difference;
- where the replay's time goes (cProfile, cumulative shares);
- peak RSS of a replay of the long bag, in a child process (``ru_maxrss``).

Run alone (``.venv/bin/python bench/replay.py [--quick]``) or from ``bench/run.py``;
prints JSON lines ``{"name", "value", "unit"}``.
"""

from __future__ import annotations

import argparse
import cProfile
import json
import math
import os
import pstats
import resource
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from rosbags.rosbag2 import Reader, StoragePlugin, Writer  # noqa: E402

from tire_eucb.bag.input_cdr import decode_input  # noqa: E402
from tire_eucb.bag.messages import IMU, JOINT_STATE, ODOMETRY, TYPESTORE, imu, joint_state, odometry  # noqa: E402
from tire_eucb.package_files import shipped_file  # noqa: E402
from tire_eucb.pipeline.parameters import write_params_file  # noqa: E402
from tire_eucb.replay.run import replay_bag  # noqa: E402

EPOCH = 1_700_000_000.0
NAMES = ["wheel_fl_joint", "wheel_fr_joint", "wheel_rl_joint", "wheel_rr_joint", "steer_fl_joint", "steer_fr_joint"]
RADIUS = 0.31
WHEELBASE = 2.7


Emit = Callable[[str, float | str, str], None]


def emit(name: str, value: float | str, unit: str) -> None:
    print(json.dumps({"name": name, "value": value, "unit": unit}), flush=True)


def write_drive_bag(path: Path, seconds: float) -> None:
    """The synthetic drive (module docstring), messages written as they are made."""
    with Writer(path, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        conns = {
            JOINT_STATE: writer.add_connection("/joint_states", JOINT_STATE, typestore=TYPESTORE),
            IMU: writer.add_connection("/imu", IMU, typestore=TYPESTORE),
            ODOMETRY: writer.add_connection("/odom", ODOMETRY, typestore=TYPESTORE),
        }
        for k in range(round(seconds * 100)):
            t = 0.01 * k
            stamp = EPOCH + t
            log = round(EPOCH * 1e9) + k * 10_000_000
            vx = 20.0 + 2.0 * math.sin(2 * math.pi * t / 10.0)
            ax = 2.0 * (2 * math.pi / 10.0) * math.cos(2 * math.pi * t / 10.0)
            r = 0.2 * math.sin(2 * math.pi * t / 4.0)
            steer = WHEELBASE * r / vx
            omega = vx / RADIUS * (1.0 + 0.01 * ax / 9.81)
            messages = [
                (JOINT_STATE, joint_state(stamp, NAMES, [0.0] * 4 + [steer, steer], [omega] * 4 + [0.0, 0.0])),
                (IMU, imu(stamp, (ax, vx * r, 9.81), (0.0, 0.0, r))),
            ]
            if k % 2 == 0:
                messages.append((ODOMETRY, odometry(stamp, (vx, 0.0, 0.0), (0.0, 0.0, r))))
            for msgtype, msg in messages:
                writer.write(conns[msgtype], log, TYPESTORE.serialize_cdr(msg, msgtype))


def raw_read_seconds(
    bag: Path, decode: Callable[[bytes, str], object] = TYPESTORE.deserialize_cdr
) -> tuple[int, float]:
    """Messages read and decoded by ``decode`` (default rosbags'), and the wall time it took."""
    start = time.perf_counter()
    n = 0
    with Reader(bag) as reader:
        for conn, _, raw in reader.messages():
            decode(raw, conn.msgtype)
            n += 1
    return n, time.perf_counter() - start


def replay_seconds(bag: Path, out: Path, params: Path) -> float:
    start = time.perf_counter()
    replay_bag(bag, out, params)
    return time.perf_counter() - start


def profile_shares(bag: Path, out: Path, params: Path) -> dict[str, float]:
    """Cumulative share of the replay's time per part."""
    profile = cProfile.Profile()
    profile.runcall(replay_bag, bag, out, params)
    stats = pstats.Stats(profile).stats  # type: ignore[attr-defined]
    total = max(ct for (_, _, _), (_, _, _, ct, _) in stats.items())
    parts = {
        "read_and_deserialise": ("reader.py", "records"),
        "pipeline_process": ("pipeline.py", "process"),
        "ukf_step": ("ukf.py", "step"),
        "measurement_prepare": ("measurement_model.py", "prepare"),
        "write_outputs": ("outputs.py", "write_forces"),
        "write_friction": ("outputs.py", "write_estimate"),
        "report_figure": ("report_figure.py", "draw_report"),
    }
    shares = {}
    for name, (file, function) in parts.items():
        ct = sum(v[3] for (f, _, fn), v in stats.items() if f.endswith(file) and fn == function)
        shares[name] = ct / total
    return shares


_CHILD = """
import resource, sys
from pathlib import Path
sys.path.insert(0, {root!r})
from tire_eucb.replay.run import replay_bag
replay_bag({bag!r}, {out!r}, {params!r})
status = Path("/proc/self/status")
lines = status.read_text().splitlines() if status.exists() else []
hwm = [line.split()[1] for line in lines if line.startswith("VmHWM:")]
print(hwm[0] if hwm else resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
"""


def peak_rss_mb(bag: Path, out: Path, params: Path) -> tuple[float, float]:
    """Peak RSS of a replay in a fresh child process [MB], and its wall time [s].

    The child's own high-water mark (``VmHWM`` of ``/proc/self/status``, in kB), not
    ``ru_maxrss``: on Linux that can carry the parent's resident size over the fork and exec,
    so a child of a larger benchmark process reported the parent's peak.
    """
    code = _CHILD.format(root=str(ROOT), bag=str(bag), out=str(out), params=str(params))
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return int(done.stdout.split()[-1]) / 1024.0, time.perf_counter() - start


def replay(quick: bool, emit: Emit = emit) -> None:
    """The replay section (module docstring); ``emit`` prints one result."""
    rate_seconds, long_seconds = (60.0, 300.0) if quick else (300.0, 3600.0)
    with tempfile.TemporaryDirectory(prefix="tire_eucb_bench_") as tmp:
        folder = Path(tmp)
        params = folder / "params.yaml"
        defaults = {"tire_file": str(shipped_file("config/tires/paper_sim.yaml"))}
        write_params_file(params, defaults)
        bag = folder / "drive"
        write_drive_bag(bag, rate_seconds)
        n, raw = raw_read_seconds(bag)
        _, own = raw_read_seconds(bag, decode_input)
        wall = replay_seconds(bag, folder / "out", params)
        emit("replay_bag_seconds", rate_seconds, "s of 100 Hz four-wheel bag")
        emit("raw_read_deserialise_rate", round(n / raw), "messages/s")
        emit("raw_read_deserialise_real_time_factor", round(rate_seconds / raw, 1), "x real time")
        emit("raw_read_input_decoder_real_time_factor", round(rate_seconds / own, 1), "x real time (bag/input_cdr.py)")
        emit("replay_real_time_factor", round(rate_seconds / wall, 1), "x real time (goal >= 50)")
        emit("replay_over_raw_read_ratio", round(raw / wall, 3), "replay speed / raw read speed")
        slow_filter = folder / "params_filter_1hz.yaml"
        write_params_file(slow_filter, {**defaults, "estimator.rate": 1.0})
        wall_1hz = replay_seconds(bag, folder / "out_1hz", slow_filter)
        emit("replay_real_time_factor_filter_1hz", round(rate_seconds / wall_1hz, 1), "x real time (UKF at 1 Hz)")
        for name, share in profile_shares(bag, folder / "profile", params).items():
            emit(f"replay_time_share_{name}", round(100 * share, 1), "% of the replay (cProfile, cumulative)")
        long_bag = folder / "long"
        start = time.perf_counter()
        subprocess.run(
            [sys.executable, __file__, "--write-bag", str(long_bag), "--seconds", str(long_seconds)], check=True
        )
        emit("long_bag_write_time", round(time.perf_counter() - start, 1), f"s for {long_seconds:g} s of bag")
        rss, long_wall = peak_rss_mb(long_bag, folder / "long_out", params)
        emit("replay_peak_rss", round(rss), f"MB for a {long_seconds / 60:g} min bag")
        emit("replay_long_bag_real_time_factor", round(long_seconds / long_wall, 1), "x real time (child process)")
        emit("bench_process_peak_rss", round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024), "MB")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a 1 min bag for the rates, 5 min for the memory")
    parser.add_argument("--write-bag", type=Path, help=argparse.SUPPRESS)
    parser.add_argument("--seconds", type=float, default=60.0, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.write_bag is not None:
        write_drive_bag(args.write_bag, args.seconds)
        return
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    replay(args.quick)


if __name__ == "__main__":
    main()
