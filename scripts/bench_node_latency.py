#!/usr/bin/python3
"""End-to-end latency and throughput of the StairNet nodelet on a bag, on wall-clock time.

    source build/ws/devel/setup.bash
    /usr/bin/python3 scripts/bench_node_latency.py --bag build/demo/demo.bag \
        [--model models/stairnet_v3_demo.onnx] [--loops 3] [--json build/bench_node.json]

Starts its own ROS master (a free port) and `roslaunch stairnet_ros stairnet.launch`, then
replays the bag itself at the bag's own pace: every message goes out at its recorded offset from
the start, with every header stamp (images, camera infos, IMU, tf) moved by the same amount so
that the stamp is the wall-clock time at which the frame is published, as a live driver stamps
it. Latency of a frame = time the StairModel for it arrives here - its input stamp (the node's
own figure, StairModel.latency_ms = publish time - stamp, is kept beside it). Throughput = stair
models received per second over the replay, against frames sent per second (the node keeps only
the newest frame when it is busy, so the difference is frames it skipped). The first loop's
first frames until the first StairModel (model loading, first allocations) are not counted.
"""

import argparse
import contextlib
import copy
import json
import os
import socket
import statistics
import subprocess
import sys
import time


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@contextlib.contextmanager
def launched_node(name, model, log_path, startup_timeout):
    """Starts a ROS master on a free port with `roslaunch stairnet_ros stairnet.launch` (the
    node in its own manager, NAME_manager) and points this process's ROS environment at it;
    stops both on exit. Shared with bench_node_resources.py."""
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{port}", ROS_HOSTNAME="127.0.0.1")
    env.pop("ROS_IP", None)
    os.environ.update({"ROS_MASTER_URI": env["ROS_MASTER_URI"], "ROS_HOSTNAME": "127.0.0.1"})
    os.makedirs(os.path.dirname(os.path.abspath(log_path)), exist_ok=True)
    log = open(log_path, "w")
    launch_args = ["roslaunch", "-p", str(port), "stairnet_ros", "stairnet.launch",
                   f"name:={name}", "output:=log"]
    if model:
        launch_args.append(f"model_path:={os.path.abspath(model)}")
    launch = subprocess.Popen(launch_args, env=env, stdout=log, stderr=subprocess.STDOUT)
    try:
        deadline = time.time() + startup_timeout
        while True:
            try:
                socket.create_connection(("127.0.0.1", port), timeout=1).close()
                break
            except OSError:
                if launch.poll() is not None or time.time() > deadline:
                    raise SystemExit(f"bench_node: roslaunch did not start a master "
                                     f"(see {log_path})")
                time.sleep(0.2)
        yield launch
    finally:
        launch.terminate()
        try:
            launch.wait(timeout=20)
        except subprocess.TimeoutExpired:
            launch.kill()
        log.close()


def load_bag(path):
    import rosbag

    messages = []  # (offset seconds from the first message, topic, message, latched)
    with rosbag.Bag(path) as bag:
        start = None
        for topic, message, t, header in bag.read_messages(return_connection_header=True):
            start = t.to_sec() if start is None else start
            latched = header.get("latching", b"0") in (b"1", "1")
            messages.append((t.to_sec() - start, topic, message, latched))
    if not messages:
        raise SystemExit(f"bench_node_latency: {path} holds no messages")
    return start, messages


def restamp(message, shift):
    """Moves every header stamp of `message` (and of its tf transforms) by `shift` (rospy
    Duration)."""
    if hasattr(message, "header"):
        message.header.stamp = message.header.stamp + shift
    for transform in getattr(message, "transforms", []):
        transform.header.stamp = transform.header.stamp + shift


def percentile(values, q):
    ordered = sorted(values)
    k = (len(ordered) - 1) * q / 100.0
    low, high = int(k), min(int(k) + 1, len(ordered) - 1)
    return ordered[low] + (ordered[high] - ordered[low]) * (k - low)


def summary(values, percentiles=(90, 99)):
    if not values:
        return {}
    result = {"count": len(values), "mean": statistics.fmean(values),
              "median": statistics.median(values)}
    result.update({f"p{q}": percentile(values, q) for q in percentiles})
    result.update({"min": min(values), "max": max(values)})
    return result


def run(args):
    import rospy
    from stairnet_ros.msg import StairModel

    bag_start, messages = load_bag(args.bag)
    color_topic = args.color_topic
    frames_per_loop = sum(1 for _, topic, _, _ in messages if topic == color_topic)
    if frames_per_loop == 0:
        raise SystemExit(f"bench_node_latency: {args.bag} has no {color_topic} messages")

    rospy.init_node("stairnet_latency_bench", anonymous=True, disable_signals=True)
    publishers = {}
    for _, topic, message, latched in messages:
        if topic not in publishers:
            publishers[topic] = rospy.Publisher(topic, type(message), queue_size=50,
                                                latch=latched)
    received = []  # (arrival wall time, StairModel)
    model_topic = f"/{args.name}/stair_model"
    rospy.Subscriber(model_topic, StairModel,
                     lambda m: received.append((time.time(), m)), queue_size=100)

    # The node subscribes to its inputs once an output has a subscriber and the model is loaded.
    deadline = time.time() + args.startup_timeout
    while publishers[color_topic].get_num_connections() == 0:
        if time.time() > deadline:
            raise SystemExit(f"bench_node_latency: the node never subscribed to {color_topic} "
                             f"within {args.startup_timeout} s")
        time.sleep(0.1)
    time.sleep(0.5)

    stamps_sent = {}  # input stamp (ns) -> wall time published
    replay_start = None
    for _ in range(args.loops):
        base = time.time() + 0.2
        # The bag's record times are its stamps (synth_to_bag.py, rosbag record): one shift puts
        # the loop's first message at `base` and keeps every other at its own offset.
        shift = rospy.Duration.from_sec(base - bag_start)
        for offset, topic, message, _ in messages:
            wait = base + offset - time.time()
            if wait > 0:
                time.sleep(wait)
            outgoing = copy.deepcopy(message)
            restamp(outgoing, shift)
            publishers[topic].publish(outgoing)
            if topic == color_topic:
                stamps_sent[outgoing.header.stamp.to_nsec()] = time.time()
                if replay_start is None:
                    replay_start = time.time()
    replay_end = time.time()
    time.sleep(args.drain)

    # Frames until the first StairModel warm the node up; later ones are measured.
    first_output_stamp = min((m.header.stamp.to_nsec() for _, m in received), default=None)
    latencies, node_latencies, inference, postprocess = [], [], [], []
    for arrival, model in received:
        stamp = model.header.stamp.to_nsec()
        if stamp not in stamps_sent or stamp == first_output_stamp:
            continue
        latencies.append((arrival - stamp * 1e-9) * 1e3)
        node_latencies.append(float(model.latency_ms))
        inference.append(float(model.inference_ms))
        postprocess.append(float(model.postprocess_ms))
    measured_sent = [s for s in stamps_sent if first_output_stamp is None or
                     s > first_output_stamp]
    duration = replay_end - replay_start if replay_start else 0.0
    measured_out = len(latencies)
    result = {
        "bag": args.bag,
        "model": args.model,
        "loops": args.loops,
        "frames_sent": len(stamps_sent),
        "frames_measured": len(measured_sent),
        "models_received": len(received),
        "models_measured": measured_out,
        "replay_seconds": duration,
        "input_rate_hz": len(stamps_sent) / duration if duration > 0 else 0.0,
        "output_rate_hz": len(received) / duration if duration > 0 else 0.0,
        "skipped_fraction": 1.0 - measured_out / len(measured_sent) if measured_sent else 0.0,
        "latency_ms": summary(latencies),
        "node_latency_ms": summary(node_latencies),
        "inference_ms": summary(inference),
        "postprocess_ms": summary(postprocess),
        "latencies_ms": latencies,
    }
    return result


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bag", required=True)
    parser.add_argument("--model", default="", help="ONNX model (default: the launch file's)")
    parser.add_argument("--loops", type=int, default=3, help="times the bag is replayed")
    parser.add_argument("--name", default="stairnet")
    parser.add_argument("--color-topic", default="/camera/color/image_raw")
    parser.add_argument("--startup-timeout", type=float, default=60.0)
    parser.add_argument("--drain", type=float, default=2.0,
                        help="seconds to wait for the last outputs after the replay")
    parser.add_argument("--json", help="write the results to this JSON file")
    parser.add_argument("--log", default="build/bench_node_launch.log")
    args = parser.parse_args(argv)
    if not os.path.exists(args.bag):
        raise SystemExit(f"bench_node_latency: no bag at {args.bag}")

    with launched_node(args.name, args.model, args.log, args.startup_timeout):
        result = run(args)
    lat = result["latency_ms"]
    if lat:
        print(f"node: {result['models_measured']} stair models, latency median "
              f"{lat['median']:.1f} ms (p90 {lat['p90']:.1f}, max {lat['max']:.1f}); "
              f"{result['output_rate_hz']:.1f} models/s for {result['input_rate_hz']:.1f} "
              f"frames/s in", flush=True)
    else:
        print("node: no stair model was received", file=sys.stderr)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=1)
    return 0 if lat else 1


if __name__ == "__main__":
    sys.exit(main())
