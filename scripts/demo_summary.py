#!/usr/bin/python3
"""The `make demo` observer: waits for the StairNet nodelet of replay.launch (started paused),
subscribes to its outputs, resumes the bag, takes an RViz screenshot during playback, and after
the bag prints a summary and writes annotated frames into the output folder.

    scripts/demo_summary.py --out demo_output --bag build/demo/stairs.bag [--display :99]
                            [--sequence build/demo/sequence] [--reference frames.json]

--reference: the bag holds real frames packed by scripts/real_to_bag.py (each frame of
frames.json the same number of times, in name order); the summary gives each frame's results
next to its reference ranges and writes its annotated frame as frame_NAME.png.

Run by scripts/demo.sh; needs the roscore, the nodelet and `rosbag play --pause` (node
/player) of replay.launch.
"""

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import threading
import time

import cv2
import numpy as np
import rosbag
import rosgraph
import rospy
from diagnostic_msgs.msg import DiagnosticArray
from sensor_msgs.msg import Image, PointCloud2
from std_srvs.srv import SetBool
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import MarkerArray

try:
    from stairnet_ros.msg import StairModel
except ImportError:  # the workspace's devel/setup.bash was not sourced
    sys.exit("demo_summary: stairnet_ros messages not found: source build/ws/devel/setup.bash")

NODE = "/stairnet"
# The same bag through a second nodelet with the shipped config/stairnet.yaml (scripts/demo.sh):
# the demo's own settings must not hide what the defaults do.
DEFAULTS_NODE = "/stairnet_defaults"
PLAYER = "/player"
# The screenshot waits for this many frames in a row with steps.
STEADY_FRAMES = 3


def wall_wait(predicate, timeout, period=0.1):
    deadline = time.time() + timeout
    while time.time() < deadline and not rospy.is_shutdown():
        value = predicate()
        if value:
            return value
        time.sleep(period)
    return None


class Observer(object):
    def __init__(self):
        self.lock = threading.Lock()
        self.models = []
        self.tracked = []
        self.geometry = None  # latest "stair geometry" diagnostics (level, message, values)
        self.debug_images = {}  # stamp -> Image
        self.processing = None  # latest "processing" diagnostics values
        self.model_status = None
        rospy.Subscriber(NODE + "/stair_model", StairModel, self.on_model, queue_size=100)
        rospy.Subscriber(NODE + "/tracked_stair_model", StairModel, self.on_tracked,
                         queue_size=100)
        rospy.Subscriber(NODE + "/debug_image", Image, self.on_debug, queue_size=10,
                         buff_size=2 ** 24)
        # RViz subscribes to these too; listening here keeps the demo independent of RViz.
        for topic, message_type in (("markers", MarkerArray), ("footholds", MarkerArray),
                                    ("riser_points", PointCloud2),
                                    ("tread_points", PointCloud2)):
            rospy.Subscriber(NODE + "/" + topic, message_type, lambda _: None, queue_size=1,
                             buff_size=2 ** 24)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diagnostics, queue_size=50)
        # The bag's odom <- base_link (one per frame), to compare per-frame footholds with
        # tracked ones in odom.
        self.odom_from_base = {}  # stamp (s) -> 4x4
        rospy.Subscriber("/tf", TFMessage, self.on_tf, queue_size=100)

    def on_model(self, model):
        with self.lock:
            self.models.append(model)

    def on_tracked(self, model):
        with self.lock:
            self.tracked.append(model)

    def on_tf(self, message):
        with self.lock:
            for t in message.transforms:
                if t.header.frame_id == "odom" and t.child_frame_id == "base_link":
                    self.odom_from_base[t.header.stamp.to_sec()] = transform_matrix(t)

    def on_debug(self, image):
        with self.lock:
            self.debug_images[image.header.stamp] = image

    def on_diagnostics(self, array):
        with self.lock:
            for status in array.status:
                values = {kv.key: kv.value for kv in status.values}
                if status.name.endswith("stairnet: processing"):
                    self.processing = values
                elif status.name.endswith("stairnet: model"):
                    self.model_status = (status.level, status.message)
                elif status.name.endswith("stairnet: stair geometry"):
                    self.geometry = (status.level, status.message, values)


class GeometryObserver(object):
    """Per-frame and tracked models of one more nodelet (no images, no clouds)."""

    def __init__(self, node):
        self.lock = threading.Lock()
        self.models = []
        self.tracked = []
        rospy.Subscriber(node + "/stair_model", StairModel, self.on(self.models), queue_size=100)
        rospy.Subscriber(node + "/tracked_stair_model", StairModel, self.on(self.tracked),
                         queue_size=100)

    def on(self, messages):
        def append(model):
            with self.lock:
                messages.append(model)
        return append


def node_running(name):
    try:
        rosgraph.Master("/demo_summary").lookupNode(name)
        return True
    except Exception:  # noqa: BLE001 - not registered (any more)
        return False


def inputs_subscribed():
    _, subscribers, _ = rosgraph.Master("/demo_summary").getSystemState()
    for topic, nodes in subscribers:
        if topic.endswith("/color/image_raw") and any(n.endswith("_manager") for n in nodes):
            return True
    return False


def screenshot(display, path):
    env = dict(os.environ, DISPLAY=display)
    result = subprocess.run(["import", "-window", "root", path], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            universal_newlines=True, timeout=60)
    if result.returncode != 0:
        print("demo: RViz screenshot failed: %s" % result.stdout.strip())
        return False
    return True


def to_bgr(image):
    array = np.frombuffer(image.data, np.uint8).reshape(image.height, image.step)
    array = array[:, :image.width * 3].reshape(image.height, image.width, 3)
    return cv2.cvtColor(array, cv2.COLOR_RGB2BGR)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", required=True)
    parser.add_argument("--frames", type=int, default=6, help="annotated frames to write")
    parser.add_argument("--display", default=os.environ.get("DISPLAY", ""),
                        help="X display of RViz for the screenshot (empty: none)")
    parser.add_argument("--screenshot-at", type=float, default=0.9,
                        help="take the screenshot from this fraction of the bag's duration on, "
                        "once the last %d frames all had steps" % STEADY_FRAMES)
    parser.add_argument("--bag", required=True, help="the bag being played (for its length)")
    parser.add_argument("--sequence", default="",
                        help="the bag's generated sequence folder (ground truth for reference)")
    parser.add_argument("--reference", default="",
                        help="frames.json of the real frames in the bag (see above)")
    args = parser.parse_args(rospy.myargv(sys.argv)[1:])
    os.makedirs(args.out, exist_ok=True)

    rospy.init_node("demo_summary", disable_signals=True)
    observer = Observer()
    defaults = GeometryObserver(DEFAULTS_NODE) if node_running(DEFAULTS_NODE) else None

    # WARN "loading ..." first; then OK (loaded) or ERROR (missing / invalid).
    loaded = wall_wait(lambda: observer.model_status if observer.model_status and
                       not observer.model_status[1].startswith("loading") else None, 120)
    if not loaded or loaded[0] != 0:
        sys.exit("demo: the StairNet model did not load: %s" % (loaded and loaded[1]))
    print("demo: model: %s" % loaded[1])
    if not wall_wait(inputs_subscribed, 30):
        sys.exit("demo: the nodelet never subscribed to the camera topics")
    rospy.wait_for_service(PLAYER + "/pause_playback", 30)
    time.sleep(1.0)  # RViz connects its displays
    rospy.ServiceProxy(PLAYER + "/pause_playback", SetBool)(False)
    print("demo: playing the bag")

    with rosbag.Bag(args.bag) as bag:
        shot_stamp = rospy.Time.from_sec(bag.get_start_time() + args.screenshot_at * (
            bag.get_end_time() - bag.get_start_time()))
    shot = os.path.join(args.out, "rviz.png")
    took_shot = False
    started = time.time()
    while node_running(PLAYER):
        with observer.lock:
            latest = observer.models[-1].header.stamp if observer.models else None
            recent = observer.models[-STEADY_FRAMES:]
        # While a stair is in view: the overlay, clouds, labels and footholds are all shown.
        steady = len(recent) == STEADY_FRAMES and all(m.step_count > 0 for m in recent)
        if args.display and not took_shot and latest is not None and latest >= shot_stamp and \
                steady:
            took_shot = screenshot(args.display, shot)
            if took_shot:
                print("demo: RViz screenshot %s" % shot)
        if time.time() - started > 600:
            sys.exit("demo: the bag did not finish within 10 minutes")
        time.sleep(0.2)

    # After the bag: the frames in the slot are processed within a second or two.
    def drained():
        with observer.lock:
            values = observer.processing
        if not values:
            return None
        total = int(values["frames processed"]) + int(values["frames dropped"]) + \
            int(values["frames rejected"])
        return values if total == int(values["frames in"]) else None
    time.sleep(2.0)
    values = wall_wait(drained, 15) or observer.processing
    if args.display and not took_shot:
        took_shot = screenshot(args.display, shot)

    with observer.lock:
        models = list(observer.models)
        tracked = list(observer.tracked)
        debug_images = dict(observer.debug_images)
        geometry = observer.geometry
    summary = summarize(values, models)
    summary += summarize_geometry(models, tracked, geometry, args.sequence)
    if defaults is not None:
        with defaults.lock:
            default_models, default_tracked = list(defaults.models), list(defaults.tracked)
        summary.append("---- the same with the shipped config/stairnet.yaml (%s) ----" %
                       DEFAULTS_NODE)
        summary += summarize_geometry(default_models, default_tracked, None, "")[1:]
    with observer.lock:
        odom_from_base = dict(observer.odom_from_base)
    summary += summarize_footholds(models, tracked, odom_from_base)
    write_geometry_table(models, tracked, os.path.join(args.out, "stair_geometry.csv"))
    if args.reference:
        reference_lines, reference_frames = summarize_reference(
            models, debug_images, args.bag, args.reference, args.out)
        summary += reference_lines
    written = write_frames(models, debug_images, args.out, args.frames)
    if args.reference:
        written += reference_frames
    summary.append("annotated frames: %s" % (", ".join(written) or "none"))
    summary.append("RViz screenshot: %s" % (shot if took_shot else "none"))
    summary.append("per-frame geometry table: %s" % os.path.join(args.out,
                                                                 "stair_geometry.csv"))
    text = "\n".join(summary)
    print(text)
    with open(os.path.join(args.out, "summary.txt"), "w") as handle:
        handle.write(text + "\n")
    return 0 if models else 1


def summarize(values, models):
    values = values or {}
    with_stairs = [m for m in models if m.detected]
    latencies = [m.latency_ms for m in models]
    lines = [len(m.lines) for m in models]
    convex = sum(1 for m in models for l in m.lines if l.type == l.CONVEX)
    steps = [m.step_count for m in models]
    out = ["==== StairNet demo summary ===="]
    out.append("frames in: %s   processed: %s   dropped: %s   rejected: %s" % (
        values.get("frames in", "?"), values.get("frames processed", "?"),
        values.get("frames dropped", "?"), values.get("frames rejected", "?")))
    out.append("frames with stairs: %d of %d processed (%.0f %%)" % (
        len(with_stairs), len(models), 100.0 * len(with_stairs) / max(len(models), 1)))
    if models:
        out.append("median latency: %.1f ms (stamp to publish, simulated time); median "
                   "inference %.1f ms, post-processing %.1f ms" % (
                       statistics.median(latencies),
                       statistics.median(m.inference_ms for m in models),
                       statistics.median(m.postprocess_ms for m in models)))
        out.append("lines found: %d (%d convex, %d concave), %.1f per frame, up to %d" % (
            sum(lines), convex, sum(lines) - convex, sum(lines) / len(models), max(lines)))
        out.append("steps found: %d frames with steps, median %d, up to %d per frame" % (
            sum(1 for s in steps if s > 0), statistics.median(steps), max(steps)))
        out.append("points per frame (median): riser %d, tread %d" % (
            statistics.median(m.riser_point_count for m in models),
            statistics.median(m.tread_point_count for m in models)))
    return out


def finite(value):
    return value is not None and math.isfinite(value)


def median_of(values, unit_scale=1.0, fmt="%.3f"):
    values = [v for v in values if finite(v)]
    return fmt % (statistics.median(values) * unit_scale) if values else "n/a"


def summarize_geometry(models, tracked, geometry, sequence_dir):
    """The 3D stair model: per frame, tracked, and the tracked rise's frame-to-frame change."""
    out = ["---- 3D stair model ----"]
    if geometry:
        out.append("stair geometry diagnostics: %s (gravity source %s)" % (
            geometry[1], geometry[2].get("gravity source", "?")))
    with_steps = [m for m in models if m.step_count > 0]
    frames = sorted(set(m.header.frame_id for m in models))
    out.append("per frame (~stair_model, frame %s): steps found in %d of %d frames; median "
               "steps %s, rise %s m, run %s m, width %s m" % (
                   "/".join(frames) or "-", len(with_steps), len(models),
                   median_of([float(m.step_count) for m in with_steps], fmt="%.0f"),
                   median_of([m.mean_rise for m in with_steps]),
                   median_of([m.mean_run for m in with_steps]),
                   median_of([m.width for m in with_steps])))
    if sequence_dir:
        path = os.path.join(sequence_dir, "sequence.json")
        if os.path.isfile(path):
            with open(path) as handle:
                stair = json.load(handle).get("stair", {})
            out.append("ground truth of the generated stair: %s, %s steps, rise %.3f m, run "
                       "%.3f m, width %.3f m" % (
                           stair.get("direction", "?"), stair.get("step_count", "?"),
                           stair.get("rise", float("nan")), stair.get("run", float("nan")),
                           stair.get("width", float("nan"))))
    detected = [t for t in tracked if t.detected]
    ids = sorted(set(t.stair_id for t in detected))
    out.append("tracked (~tracked_stair_model, frame %s): %d messages, a stair in %d; stair "
               "ids %s" % ("/".join(sorted(set(t.header.frame_id for t in tracked))) or "-",
                           len(tracked), len(detected), ids or "none"))
    if not detected:
        return out
    last = detected[-1]
    out.append("tracked stair %d (last): %s, %d steps, rise %.3f m, run %.3f m, width %.3f m, "
               "distance to first step %.2f m, confidence %.2f" % (
                   last.stair_id, {1: "ascending", 2: "descending"}.get(last.direction,
                                                                          "unknown"),
                   last.step_count, last.mean_rise, last.mean_run, last.width,
                   last.distance_to_first_step, last.confidence))
    # Target: the tracked model is steady (rise varies < 1 cm frame to frame). Changes between
    # consecutive messages of the same stair.
    changes = [abs(b.mean_rise - a.mean_rise) for a, b in zip(detected, detected[1:])
               if a.stair_id == b.stair_id and finite(a.mean_rise) and finite(b.mean_rise)]
    rises = [t.mean_rise for t in detected if finite(t.mean_rise)]
    switches = sum(1 for a, b in zip(detected, detected[1:]) if a.stair_id != b.stair_id)
    out.append("published stair id changed %d times (one stair in the bag)" % switches)
    if changes:
        worst = max(changes)
        out.append("tracked rise frame to frame: max change %.1f mm, median %.2f mm over %d "
                   "frame pairs; range %.1f mm (%.3f..%.3f m): %s the < 10 mm target" % (
                       worst * 1e3, statistics.median(changes) * 1e3, len(changes),
                       (max(rises) - min(rises)) * 1e3, min(rises), max(rises),
                       "meets" if worst < 0.01 else "MISSES"))
    return out


def within(value, bounds):
    return finite(value) and bounds[0] <= value <= bounds[1]


def summarize_reference(models, debug_images, bag_path, reference_path, out_dir):
    """Per real frame: what the node found next to frames.json's reference ranges, and the
    frame's annotated image (the last copy with lines, else the last copy)."""
    with open(reference_path) as handle:
        frames = json.load(handle)
    names = sorted(name for name in frames if not name.startswith("_"))
    with rosbag.Bag(bag_path) as bag:
        stamps = [m.header.stamp for _, m, _ in
                  bag.read_messages(topics=["/camera/color/image_raw"])]
    copies = max(len(stamps) // max(len(names), 1), 1)
    name_of = {stamp: names[min(i // copies, len(names) - 1)] for i, stamp in enumerate(stamps)}
    out = ["---- real frames (%s) ----" % reference_path]
    written = []
    for name in names:
        reference = frames[name].get("reference", {})
        mine = [m for m in models if name_of.get(m.header.stamp) == name]
        with_steps = [m for m in mine if m.step_count > 0]
        steps = median_of([float(m.step_count) for m in with_steps], fmt="%.0f")
        rise = statistics.median([m.mean_rise for m in with_steps if finite(m.mean_rise)] or
                                 [float("nan")])
        run = statistics.median([m.mean_run for m in with_steps if finite(m.mean_run)] or
                                [float("nan")])
        directions = sorted(set({1: "ascending", 2: "descending"}.get(m.direction, "unknown")
                                for m in with_steps))
        out.append("frame %s: %d copies processed, stairs detected in %d, steps in %d" % (
            name, len(mine), sum(1 for m in mine if m.detected), len(with_steps)))
        ranges = [("steps", steps, reference.get("steps"), "%s"),
                  ("rise", "%.3f m" % rise if finite(rise) else "n/a", reference.get("rise"),
                   "%.3f m"),
                  ("run", "%.3f m" % run if finite(run) else "n/a", reference.get("run"),
                   "%.3f m")]
        for label, found, bounds, fmt in ranges:
            if not bounds:
                continue
            value = float(found.split()[0]) if found != "n/a" else float("nan")
            out.append("  %-9s found %-9s reference %s .. %s: %s" % (
                label, found, fmt % bounds[0], fmt % bounds[1],
                "within" if within(value, bounds) else "OUTSIDE"))
        out.append("  direction found %s, reference %s" % (
            "/".join(directions) or "none", reference.get("direction", "?")))
        if reference.get("note"):
            out.append("  (%s)" % reference["note"])
        shown = [m for m in mine if m.header.stamp in debug_images]
        if shown:
            pick = ([m for m in shown if m.lines] or shown)[-1]
            path = os.path.join(out_dir, "frame_%s.png" % name)
            cv2.imwrite(path, to_bgr(debug_images[pick.header.stamp]))
            written.append(os.path.basename(path))
    return out, written

def foothold_corners(model, transform=None):
    """The usable foothold regions of a StairModel: per step a list of four (x, y, z) corners,
    moved by `transform` (a 4x4 matrix) when given."""
    regions = []
    for step in model.steps:
        if step.foothold_status != step.FOOTHOLD_OK or len(step.foothold.points) != 4:
            continue
        corners = np.array([[p.x, p.y, p.z, 1.0] for p in step.foothold.points])
        if transform is not None:
            corners = corners.dot(transform.T)
        regions.append(corners[:, :3])
    return regions


def transform_matrix(stamped):
    t, q = stamped.transform.translation, stamped.transform.rotation
    x, y, z, w = q.x, q.y, q.z, q.w
    m = np.eye(4)
    m[:3, :3] = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                 [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                 [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    m[:3, 3] = [t.x, t.y, t.z]
    return m


def corner_changes(sequence, match_distance=0.12):
    """Frame-to-frame movement of the foothold corners (metres): each region of a frame
    against the previous frame's region nearest to it (the same step when its centre is within
    match_distance), the mean of its four corners' displacements."""
    changes = []
    for previous, current in zip(sequence, sequence[1:]):
        if not previous or not current:
            continue
        for region in current:
            centre = region.mean(axis=0)
            nearest = min(previous, key=lambda r: np.linalg.norm(r.mean(axis=0) - centre))
            if np.linalg.norm(nearest.mean(axis=0) - centre) <= match_distance:
                changes.append(float(np.linalg.norm(region - nearest, axis=1).mean()))
    return changes


def nearest_transform(transforms, stamp, max_gap=0.05):
    """The transform nearest in time to `stamp` (seconds), within max_gap; None otherwise."""
    if not transforms:
        return None
    nearest = min(transforms, key=lambda t: abs(t - stamp))
    return transforms[nearest] if abs(nearest - stamp) <= max_gap else None


def summarize_footholds(models, tracked, odom_from_base):
    """Footholds: how many usable regions, and how much their corners move from frame to
    frame, per frame (moved into odom with the bag's tf) against tracked (odom)."""
    out = ["---- footholds (~footholds, StairStep.foothold) ----"]
    per_frame, frame_ids = [], set()
    for m in models:
        transform = None
        if m.header.frame_id == "base_link":
            transform = nearest_transform(odom_from_base, m.header.stamp.to_sec())
        if transform is not None or m.header.frame_id == "odom":
            frame_ids.add("odom")
        else:
            frame_ids.add(m.header.frame_id + " (no odom <- base_link)")
        per_frame.append(foothold_corners(m, transform))
    tracked_regions = [foothold_corners(t) for t in tracked if t.detected]
    flags = {}
    for m in models:
        for step in m.steps:
            flags[step.foothold_status] = flags.get(step.foothold_status, 0) + 1
    names = {0: "ok", 1: "empty", 2: "too shallow", 3: "back edge hidden", 4: "no tread",
             5: "edge uncertain", 6: "no depth support", 7: "not seen by the depth"}
    out.append("per-frame steps by foothold status: %s" % (", ".join(
        "%s %d" % (names.get(k, str(k)), v) for k, v in sorted(flags.items())) or "none"))
    rows = []
    for name, sequence in (("per frame (%s)" % "/".join(sorted(frame_ids)) if frame_ids
                            else "per frame", per_frame), ("tracked (odom)", tracked_regions)):
        changes = corner_changes(sequence)
        usable = sum(len(regions) for regions in sequence)
        if changes:
            ordered = sorted(changes)
            p95 = ordered[min(len(ordered) - 1, int(0.95 * len(ordered)))]
            rows.append((name, statistics.median(changes)))
            out.append("foothold corners frame to frame, %s: median %.1f mm, 95th %.1f mm, max "
                       "%.1f mm over %d region pairs (%d usable regions)" % (
                           name, statistics.median(changes) * 1e3, p95 * 1e3,
                           ordered[-1] * 1e3, len(changes), usable))
        else:
            out.append("foothold corners frame to frame, %s: no region pairs (%d usable "
                       "regions)" % (name, usable))
    if len(rows) == 2:
        out.append("tracked footholds %s steadier than per-frame ones (median %.1f vs %.1f mm)"
                   % ("are" if rows[1][1] < rows[0][1] else "are NOT", rows[1][1] * 1e3,
                      rows[0][1] * 1e3))
    return out


def write_geometry_table(models, tracked, path):
    """Per processed frame: the per-frame and the tracked stair's step count, rise, run, width."""
    tracked_at = {t.header.stamp: t for t in tracked}
    with open(path, "w") as handle:
        handle.write("stamp,steps,rise,run,width,tracked_id,tracked_steps,tracked_rise,"
                     "tracked_run,tracked_width\n")
        for m in models:
            t = tracked_at.get(m.header.stamp)
            row = [m.header.stamp.to_sec(), m.step_count, m.mean_rise, m.mean_run, m.width]
            row += [t.stair_id, t.step_count, t.mean_rise, t.mean_run, t.width] if t and \
                t.detected else [0, 0, float("nan"), float("nan"), float("nan")]
            handle.write(",".join("%.4f" % v if isinstance(v, float) else str(v)
                                  for v in row) + "\n")


def write_frames(models, debug_images, out_dir, count):
    """Overlays of `count` frames spread over the bag, preferring frames with lines."""
    candidates = [i for i, m in enumerate(models) if m.header.stamp in debug_images]
    if not candidates:
        return []
    with_lines = [i for i in candidates if models[i].lines] or candidates
    picks = sorted(set(with_lines[int(k * (len(with_lines) - 1) / max(count - 1, 1))]
                       for k in range(min(count, len(with_lines)))))
    written = []
    for index in picks:
        path = os.path.join(out_dir, "frame_%03d.png" % index)
        cv2.imwrite(path, to_bgr(debug_images[models[index].header.stamp]))
        written.append(os.path.basename(path))
    return written


if __name__ == "__main__":
    sys.exit(main())
