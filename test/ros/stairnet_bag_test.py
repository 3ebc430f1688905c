#!/usr/bin/env python3
"""rostest: the nodelet on a generated bag played by a real `rosbag play --clock`.

Checks that hold with any model: lazy subscription, every output carries an input stamp and the
right frame, clouds are back-projections of the bag's depth, 3D line endpoints project onto the
image endpoints, markers follow the lines of their frame (DELETEALL first), the StairModel's
counts match the clouds, and frames in = processed + dropped in the diagnostics. The 3D stair
model: with the bag's tf the StairModel is in base_link (~target_frame) and gravity-aligned, the
tracked model arrives with every frame in odom (~fixed_frame), a tracked stair has an id,
geometry fields are finite and consistent wherever steps were found, the geometry markers
are in base_link / odom, and ~step_labels name each step of both models (index, rise, run). With the bundled demo model also: stairs found in at least half of the
frames and >= 95 % of riser/tread points on ground-truth riser/tread pixels."""

import json
import math
import os
import subprocess
import sys
import time
import unittest

import cv2
import numpy as np
import rosbag
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticStatus
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import Image, PointCloud2
from stairnet_ros.msg import StairLine, StairModel
from visualization_msgs.msg import Marker, MarkerArray

import stairnet_rostest as rt

NODE = "stairnet"
MANAGER = "/manager"
COLOR = "/camera/color/image_raw"
DEPTH = "/camera/aligned_depth_to_color/image_raw"
DEPTH_INFO = "/camera/aligned_depth_to_color/camera_info"
FRAME = "camera_color_optical_frame"
TARGET_FRAME, FIXED_FRAME = "base_link", "odom"  # config/stairnet.yaml
# Ascending: risers and treads are both in view (from the top of a descent only treads are).
FRAMES, RATE, SEED, DIRECTION = 30, 15, 1, "ascending"
PLAY_RATE = 0.5  # slower than real time, so that most frames are processed on 2 cores
MIN_DEPTH, MAX_DEPTH = 0.2, 6.0  # config/stairnet.yaml
RISER, TREAD = 1, 2  # stairnet::SurfaceClass


def argument(name, default):
    argv = rospy.myargv(sys.argv)
    return argv[argv.index(name) + 1] if name in argv else default


def generated_bag(data_dir):
    """The sequence folder and bag, generated once per data_dir."""
    sequence = rt.generated_sequence(data_dir, FRAMES, RATE, SEED, DIRECTION)
    bag = os.path.join(data_dir, "stairs_f%d_s%d_%s.bag" % (FRAMES, SEED, DIRECTION))
    return sequence, rt.packed_bag(sequence, bag)


def cloud_points(cloud):
    """N x 3 float32 array of a PointCloud2's x, y, z."""
    count = cloud.width * cloud.height
    offsets = {field.name: field.offset for field in cloud.fields}
    raw = np.frombuffer(cloud.data, np.uint8).reshape(count, cloud.point_step)
    return np.stack([raw[:, offsets[a]:offsets[a] + 4].copy().view(np.float32)[:, 0]
                     for a in "xyz"], axis=1)


def project(points, info):
    fx, cx, fy, cy = info.K[0], info.K[2], info.K[4], info.K[5]
    return points[:, 0] / points[:, 2] * fx + cx, points[:, 1] / points[:, 2] * fy + cy


def is_nan_point(p):
    return math.isnan(p.x) and math.isnan(p.y) and math.isnan(p.z)


def matrix_of(transform):
    """4 x 4 parent_from_child of a sequence.json transform (translation, rotation x y z w)."""
    x, y, z, w = transform["rotation"]
    m = np.eye(4)
    m[:3, :3] = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                 [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                 [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    m[:3, 3] = transform["translation"]
    return m


def parent_from_child(static_transforms, parent, child):
    """Composes the static chain parent -> ... -> child."""
    m = np.eye(4)
    while child != parent:
        link = next(t for t in static_transforms if t["child"] == child)
        m = matrix_of(link["transform"]) @ m
        child = link["parent"]
    return m


def finite(*values):
    return all(math.isfinite(v) for v in values)


class StairNetBagTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("stairnet_bag_test")
        data_dir = argument("--data-dir", "/tmp/stairnet_rostest")
        os.makedirs(data_dir, exist_ok=True)
        cls.sequence_dir, cls.bag_path = generated_bag(data_dir)
        cls.model_path = rospy.get_param("/%s/model_path" % NODE)
        cls.demo_model = os.path.basename(cls.model_path) == "stairnet_v3_demo.onnx"
        # What the bag holds: colour stamps in frame order, the depth of each, the intrinsics.
        cls.stamps, cls.depth_of = [], {}
        cls.info = None
        with rosbag.Bag(cls.bag_path) as bag:
            for topic, message, _ in bag.read_messages(topics=[COLOR, DEPTH, DEPTH_INFO]):
                if topic == COLOR:
                    cls.stamps.append(message.header.stamp)
                elif topic == DEPTH:
                    cls.depth_of[message.header.stamp] = rt.image_array(message)
                elif cls.info is None:
                    cls.info = message
        cls.index_of = {stamp: i for i, stamp in enumerate(cls.stamps)}
        with open(os.path.join(cls.sequence_dir, "sequence.json")) as f:
            statics = json.load(f)["static_transforms"]
        cls.camera_from_target = np.linalg.inv(parent_from_child(statics, TARGET_FRAME, FRAME))
        cls.diagnostics = rt.DiagnosticsWatcher()
        status = cls.diagnostics.wait_for(NODE + ": model", DiagnosticStatus.OK, "loaded", 90)
        assert status, "model %s never loaded: %s" % (cls.model_path,
                                                       cls.diagnostics.describe(NODE))

    def inputs_subscribed(self):
        return all(MANAGER in rt.subscribers_of(topic) for topic in (COLOR, DEPTH, DEPTH_INFO))

    def inputs_unsubscribed(self):
        return not any(MANAGER in rt.subscribers_of(topic) for topic in (COLOR, DEPTH, DEPTH_INFO))

    def test_1_subscribes_to_inputs_only_while_an_output_is_subscribed(self):
        time.sleep(1.0)  # the model is loaded and nothing listens: nothing is subscribed
        self.assertTrue(self.inputs_unsubscribed(), "subscribed to inputs without listeners")
        for topic, message_type in (("stair_model", StairModel), ("debug_image", Image),
                                    ("tread_points", PointCloud2)):
            listener = rt.Collector("/%s/%s" % (NODE, topic), message_type)
            self.assertTrue(rt.wait_until(self.inputs_subscribed, 15),
                            "a ~%s subscriber did not make the nodelet subscribe" % topic)
            listener.unregister()
            self.assertTrue(rt.wait_until(self.inputs_unsubscribed, 15),
                            "the nodelet stayed subscribed after ~%s lost its subscriber" % topic)

    def test_1_rgb_only_advertises_only_what_it_publishes(self):
        published = set(topic for topic, _ in rospy.get_published_topics("/rgb_only"))
        for topic in ("stair_model", "debug_image"):
            self.assertIn("/rgb_only/" + topic, published)
        for topic in ("markers", "riser_points", "tread_points", "tracked_stair_model",
                      "footholds", "step_labels"):
            self.assertNotIn("/rgb_only/" + topic, published, "needs depth")

    def test_2_bag_replay(self):
        models = rt.Collector("/%s/stair_model" % NODE, StairModel, queue_size=100)
        tracked = rt.Collector("/%s/tracked_stair_model" % NODE, StairModel, queue_size=100)
        markers = rt.Collector("/%s/markers" % NODE, MarkerArray, queue_size=100)
        labels = rt.Collector("/%s/step_labels" % NODE, MarkerArray, queue_size=100)
        risers = rt.Collector("/%s/riser_points" % NODE, PointCloud2, queue_size=100)
        treads = rt.Collector("/%s/tread_points" % NODE, PointCloud2, queue_size=100)
        debug = rt.Collector("/%s/debug_image" % NODE, Image, queue_size=100)
        self.assertTrue(rt.wait_until(self.inputs_subscribed, 15), "inputs never subscribed")
        time.sleep(0.5)  # image_transport's and rosbag's connections settle
        since = time.time()
        player = subprocess.run(
            ["rosbag", "play", "--clock", "--quiet", "-d", "1", "-r", str(PLAY_RATE),
             self.bag_path], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
            universal_newlines=True, timeout=FRAMES / RATE / PLAY_RATE + 60)
        self.assertEqual(player.returncode, 0, player.stdout)

        # Drained: the counters stop moving (frames may still be in transport when the player
        # exits) and every frame in is processed or dropped.
        last_seen = {"counts": None, "since": time.time()}

        def drained():
            status = self.diagnostics.latest(NODE + ": processing")
            if status is None:
                return None
            values = {kv.key: kv.value for kv in status.values}
            counts = {key: int(values[key]) for key in (
                "frames in", "frames processed", "frames dropped", "frames rejected")}
            done = (counts["frames processed"] + counts["frames dropped"] +
                    counts["frames rejected"] == counts["frames in"] and counts["frames in"] > 0)
            if counts != last_seen["counts"]:
                last_seen.update(counts=counts, since=time.time())
                return None
            steady = time.time() - last_seen["since"] >= 2.0
            return counts if steady and done and \
                len(models.snapshot()) >= counts["frames processed"] else None
        counts = rt.wait_until(drained, 30)
        self.assertIsNotNone(counts, "frames in != processed + dropped + rejected after the "
                             "bag: %s" % self.diagnostics.describe(NODE, since))
        received = models.snapshot()
        # The last clouds and images may still be on their way (megabytes each).
        rt.wait_until(lambda: all(len(c.snapshot()) >= len(received)
                                  for c in (tracked, markers, labels, risers, treads,
                                            debug)), 20)
        print("model %s: frames in %d, processed %d, dropped %d, rejected %d; %d StairModels" % (
            self.model_path, counts["frames in"], counts["frames processed"],
            counts["frames dropped"], counts["frames rejected"], len(received)))
        self.assertEqual(counts["frames rejected"], 0)
        self.assertGreaterEqual(counts["frames in"], FRAMES - 2, "frames lost before the node")
        self.assertLessEqual(counts["frames in"], FRAMES)
        self.assertEqual(len(received), counts["frames processed"])
        self.assertGreater(len(received), 0)

        self.check_models(received)
        self.check_tracked(received, tracked.snapshot())
        geometry = self.diagnostics.latest(NODE + ": stair geometry")
        self.assertIsNotNone(geometry, "no 'stair geometry' diagnostics")
        self.assertEqual(geometry.level, DiagnosticStatus.OK, geometry.message)
        self.assertIn("gravity from tf", geometry.message)
        self.check_markers(received, markers.snapshot())
        self.check_step_labels(received, tracked.snapshot(), labels.snapshot())
        self.check_clouds(received, risers.snapshot(), RISER)
        self.check_clouds(received, treads.snapshot(), TREAD)
        self.check_debug_images(received, debug.snapshot())
        if self.demo_model:
            detected = sum(1 for model in received if model.detected)
            print("demo model: stairs found in %d of %d processed frames" % (detected,
                                                                           len(received)))
            self.assertGreaterEqual(detected, 0.5 * len(received))

    def test_3_replay_again_resets_the_tracker(self):
        """The bag played once more, as with `rosbag play --loop`: time jumps back to its start.
        The tracker starts over (no stair from the first pass at the start of the second, ids
        from 1 again) and the log says so."""
        tracked = rt.Collector("/%s/tracked_stair_model" % NODE, StairModel, queue_size=100)
        log = rt.Collector("/rosout", Log, queue_size=1000)
        self.assertTrue(rt.wait_until(self.inputs_subscribed, 15), "inputs never subscribed")
        time.sleep(0.5)
        player = subprocess.run(
            ["rosbag", "play", "--clock", "--quiet", "-d", "1", "-r", str(PLAY_RATE),
             self.bag_path], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
            universal_newlines=True, timeout=FRAMES / RATE / PLAY_RATE + 60)
        self.assertEqual(player.returncode, 0, player.stdout)
        rt.wait_until(lambda: any("tracker reset" in m.msg for m in log.snapshot()), 20)
        messages = [m.msg for m in log.snapshot() if m.name.endswith(NODE) or "manager" in m.name]
        self.assertTrue(any("time jumped back" in m and "tracker reset" in m for m in messages),
                        "no 'time jumped back ... tracker reset' in the log")
        models = tracked.snapshot()
        self.assertGreater(len(models), 0)
        first_stamp = min(self.stamps)
        # The second pass starts with a fresh tracker: its first model holds no track yet.
        self.assertFalse(models[0].detected,
                         "a stair of the first pass at %s" % models[0].header.stamp.to_sec())
        self.assertGreaterEqual(models[0].header.stamp, first_stamp)
        ids = set(m.stair_id for m in models if m.detected)
        self.assertTrue(ids <= {1, 2}, "stair ids of the first pass go on: %s" % sorted(ids))

    def check_models(self, models):
        stamps = [model.header.stamp for model in models]
        self.assertEqual(len(set(stamps)), len(stamps), "a frame was published twice")
        self.assertEqual(stamps, sorted(stamps, key=lambda s: self.index_of.get(s, -1)),
                         "StairModels out of order")
        width, height = self.info.width, self.info.height
        for model in models:
            self.assertIn(model.header.stamp, self.index_of, "stamp is no input stamp")
            # Every 3D field, the lines' endpoints too, is in ~target_frame: the bag has its tf.
            self.assertEqual(model.header.frame_id, TARGET_FRAME)
            self.assertTrue(model.gravity_aligned)
            self.assertEqual(model.stair_id, 0, "per-frame models carry no track id")
            self.check_geometry(model)
            self.assertGreater(model.inference_ms, 0.0)
            self.assertGreaterEqual(model.postprocess_ms, 0.0)
            # Letterbox, masks, clouds and the stair model of a 640x480 frame cost CPU time.
            self.assertGreater(model.overhead_cpu_ms, 0.0)
            self.assertTrue(math.isfinite(model.latency_ms))
            if model.lines:
                self.assertTrue(model.detected)
            for line in model.lines:
                self.assertIn(line.type, (StairLine.CONVEX, StairLine.CONCAVE))
                self.assertLessEqual(line.image_start.x, line.image_end.x, "left endpoint first")
                for image_point, point in ((line.image_start, line.start),
                                           (line.image_end, line.end)):
                    # The linker clips fitted lines to the image (up to float rounding).
                    margin = 0.01
                    self.assertTrue(-margin <= image_point.x <= width + margin and
                                    -margin <= image_point.y <= height + margin,
                                    "image endpoint (%.2f, %.2f) outside the %dx%d image" % (
                                        image_point.x, image_point.y, width, height))
                    if is_nan_point(point):
                        continue
                    in_camera = self.camera_from_target @ np.array([point.x, point.y, point.z,
                                                                    1.0])
                    self.assertTrue(MIN_DEPTH - 1e-4 <= in_camera[2] <= MAX_DEPTH + 1e-4)
                    # Back-projected at the endpoint (pixel centres at +0.5).
                    u, v = project(in_camera[None, :3], self.info)
                    self.assertAlmostEqual(u[0], image_point.x - 0.5, delta=0.01)
                    self.assertAlmostEqual(v[0], image_point.y - 0.5, delta=0.01)

    def check_geometry(self, model):
        """Consistency of the geometry fields, whatever the model found."""
        self.assertEqual(len(model.steps), model.step_count)
        if model.step_count == 0:
            self.assertTrue(math.isnan(model.mean_rise), "a rise without steps")
            return
        self.assertTrue(model.detected)
        self.assertTrue(finite(model.distance_to_first_step), model.distance_to_first_step)
        self.assertTrue(finite(model.confidence), model.confidence)
        # A step whose riser is cut by the image border has an inferred height and a NaN rise;
        # the mean is over the measured rises.
        measured_rises = [step.rise for step in model.steps if finite(step.rise)]
        if measured_rises:
            self.assertTrue(0.0 < model.mean_rise < 1.0, model.mean_rise)
        else:
            self.assertTrue(math.isnan(model.mean_rise), model.mean_rise)
        if model.step_count >= 2:
            self.assertTrue(finite(model.mean_run) and model.mean_run > 0.0, model.mean_run)
        q = model.stair_pose.orientation
        self.assertAlmostEqual(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w, 1.0, places=4)
        for index, step in enumerate(model.steps):
            self.assertEqual(step.index, index)
            self.assertTrue(math.isnan(step.rise) or step.rise > 0.0, step.rise)
            self.assertTrue(finite(step.nosing_start.x, step.nosing_start.y, step.nosing_start.z,
                                   step.nosing_end.x, step.nosing_end.y, step.nosing_end.z))

    def check_tracked(self, models, tracked):
        """~tracked_stair_model: with every processed frame, in odom, ids on tracked stairs."""
        self.assertEqual([t.header.stamp for t in tracked], [m.header.stamp for m in models])
        ids = set()
        for t in tracked:
            self.assertEqual(t.header.frame_id, FIXED_FRAME)
            self.assertEqual(t.lines, [], "the tracked model holds geometry only")
            if not t.detected:
                self.assertEqual(t.step_count, 0)
                # Not estimated: NaN, and a pose that is a quaternion, as in per-frame models.
                for value in (t.mean_rise, t.mean_run, t.width, t.mean_rise_stddev,
                              t.mean_run_stddev, t.distance_to_first_step):
                    self.assertTrue(math.isnan(value), value)
                q = t.stair_pose.orientation
                self.assertEqual((q.x, q.y, q.z, q.w), (0.0, 0.0, 0.0, 1.0))
                continue
            self.assertNotEqual(t.stair_id, 0)
            self.assertTrue(t.gravity_aligned)
            ids.add(t.stair_id)
            self.check_geometry(t)
            # The bag's floor is odom's z = 0: no tracked step there (the floor labelled tread
            # is no step), and each step's own rise agrees with the nosings' spacing.
            heights = [0.5 * (s.nosing_start.z + s.nosing_end.z) for s in t.steps]
            self.assertGreater(min(heights), 0.5 * t.mean_rise, "a tracked step on the floor")
            for step in t.steps:
                if finite(step.rise):
                    self.assertLess(abs(step.rise - t.mean_rise), 0.35 * t.mean_rise, step.rise)
        steps = [m.step_count for m in models]
        rises = [t.mean_rise for t in tracked if t.detected]
        print("3D stair model: steps found in %d of %d frames (%s); tracked in %d frames, "
              "stair ids %s, mean rise %s" % (
                  sum(1 for n in steps if n > 0), len(steps), steps, len(rises), sorted(ids),
                  ["%.3f" % r for r in rises]))
        # One id per stair is the tracker's job on consistent detections (asserted on exact
        # ray-cast stairs in test/nodelet/stair_geometry_stage_test.cpp); here it would measure
        # the model: the early demo model's detections are noisy enough (a run of 0.36 m
        # instead of 0.22 m) that a frame may start a second track.

    def cleared_array_model(self, array, by_stamp):
        """A marker array's first marker (a DELETEALL, so that the markers of earlier frames
        disappear) and the StairModel of its stamp."""
        self.assertGreaterEqual(len(array.markers), 1)
        first = array.markers[0]
        self.assertEqual(first.action, Marker.DELETEALL)
        model = by_stamp.get(first.header.stamp)
        self.assertIsNotNone(model, "marker stamp matches no StairModel")
        return first, model

    def check_markers(self, models, arrays):
        by_stamp = {model.header.stamp: model for model in models}
        self.assertEqual(len(arrays), len(models))
        blue, red = (0.0, 0.0, 1.0), (1.0, 0.0, 0.0)
        for array in arrays:
            first, model = self.cleared_array_model(array, by_stamp)
            lines_of = {"convex": 0, "concave": 0}
            for line in model.lines:
                lines_of["convex" if line.type == StairLine.CONVEX else "concave"] += 1
            shown = {"convex": 0, "concave": 0}
            geometry_ids = set()
            for marker in array.markers[1:]:
                self.assertEqual(marker.header.stamp, first.header.stamp)
                if marker.ns == "stair_geometry":
                    # Per frame (ids 0-2) in the target frame, tracked (10-12) in the fixed one.
                    self.assertIn(marker.id, (0, 1, 2, 10, 11, 12))
                    self.assertEqual(marker.header.frame_id,
                                     TARGET_FRAME if marker.id < 10 else FIXED_FRAME)
                    self.assertIn(marker.action, (Marker.ADD, Marker.DELETE))
                    if marker.id < 10:
                        self.assertEqual(marker.action == Marker.ADD, model.step_count > 0)
                    geometry_ids.add(marker.id)
                    continue
                self.assertEqual(marker.header.frame_id, FRAME)
                self.assertEqual(marker.action, Marker.ADD)
                self.assertEqual(marker.type, Marker.LINE_LIST)
                self.assertIn(marker.ns, shown)
                self.assertEqual(marker.id, shown[marker.ns])
                shown[marker.ns] += 1
                color = (marker.color.r, marker.color.g, marker.color.b)
                self.assertEqual(color, blue if marker.ns == "convex" else red)
                self.assertTrue(marker.points and len(marker.points) % 2 == 0)
                for p in marker.points:
                    self.assertTrue(MIN_DEPTH <= p.z <= MAX_DEPTH)
            for ns in shown:
                self.assertLessEqual(shown[ns], lines_of[ns])
            self.assertEqual(geometry_ids, {0, 1, 2, 10, 11, 12})

    def check_step_labels(self, models, tracked, arrays):
        """~step_labels: DELETEALL first, then per step of the frame's model (base_link) and of
        its tracked model (odom) a text with its index, rise and run."""
        by_stamp = {model.header.stamp: model for model in models}
        tracked_by_stamp = {t.header.stamp: t for t in tracked}
        self.assertEqual(len(arrays), len(models))

        def millimetres(metres):
            return "%d mm" % math.floor(metres * 1000.0 + 0.5) if finite(metres) else "-"
        labelled = 0
        for array in arrays:
            first, model = self.cleared_array_model(array, by_stamp)
            expected = {}
            for ns, source, frame in (("step_labels", model, TARGET_FRAME),
                                      ("tracked_step_labels",
                                       tracked_by_stamp.get(first.header.stamp), FIXED_FRAME)):
                for step in source.steps if source else []:
                    expected[(ns, step.index)] = (frame, "step %d: rise %s, run %s" % (
                        step.index, millimetres(step.rise), millimetres(step.run)))
            shown = {}
            for marker in array.markers[1:]:
                self.assertEqual(marker.header.stamp, first.header.stamp)
                self.assertEqual(marker.type, Marker.TEXT_VIEW_FACING)
                self.assertEqual(marker.action, Marker.ADD)
                shown[(marker.ns, marker.id)] = (marker.header.frame_id, marker.text)
            self.assertEqual(shown, expected)
            labelled += len(shown)
        self.assertGreater(labelled, 0, "no step labels in the whole bag")

    def check_clouds(self, models, clouds, surface):
        by_stamp = {model.header.stamp: model for model in models}
        self.assertEqual(len(clouds), len(models))
        on_ground_truth = total = 0
        for cloud in clouds:
            model = by_stamp.get(cloud.header.stamp)
            self.assertIsNotNone(model, "cloud stamp matches no StairModel")
            self.assertEqual(cloud.header.frame_id, FRAME)
            self.assertEqual([f.name for f in cloud.fields], ["x", "y", "z", "rgb"])
            count = cloud.width * cloud.height
            expected = model.riser_point_count if surface == RISER else model.tread_point_count
            self.assertEqual(count, expected)
            if count == 0:
                continue
            points = cloud_points(cloud)
            u, v = project(points, self.info)
            # Every point is the back-projection of one depth pixel of this frame's depth image.
            self.assertLess(np.max(np.abs(u - np.round(u))), 0.01)
            self.assertLess(np.max(np.abs(v - np.round(v))), 0.01)
            cols, rows = np.round(u).astype(int), np.round(v).astype(int)
            depth = self.depth_of[cloud.header.stamp]
            self.assertTrue(np.all((cols >= 0) & (cols < depth.shape[1]) & (rows >= 0) &
                                   (rows < depth.shape[0])))
            np.testing.assert_allclose(points[:, 2], depth[rows, cols] * 0.001, atol=1e-4)
            frame = self.index_of[cloud.header.stamp]
            truth = cv2.imread(os.path.join(self.sequence_dir, "gt_masks", "%06d.png" % frame),
                               cv2.IMREAD_UNCHANGED)
            on_ground_truth += int(np.count_nonzero(truth[rows, cols] == surface))
            total += count
        name = "riser" if surface == RISER else "tread"
        if total:
            print("%s points on ground-truth %s pixels: %d of %d (%.1f %%)" % (
                name, name, on_ground_truth, total, 100.0 * on_ground_truth / total))
        # The target is >= 95 % with the demo model (the clouds filtered to the frame's stair,
        # as this launch file configures them). The tiny random-weight model that stands in when
        # the demo model is not bundled has no precision to check; STAIRNET_CHECK_PRECISION=0
        # skips the check for another model.
        if self.demo_model and os.environ.get("STAIRNET_CHECK_PRECISION", "1") != "0":
            self.assertGreater(total, 0, "the demo model found no %s points" % name)
            self.assertGreaterEqual(on_ground_truth, 0.95 * total)

    def check_debug_images(self, models, images):
        stamps = set(model.header.stamp for model in models)
        self.assertEqual(len(images), len(models))
        for image in images:
            self.assertIn(image.header.stamp, stamps)
            self.assertEqual(image.header.frame_id, FRAME)
            self.assertEqual((image.encoding, image.width, image.height),
                             ("rgb8", self.info.width, self.info.height))


if __name__ == "__main__":
    rostest.rosrun("stairnet_ros", "stairnet_bag", StairNetBagTest, sys.argv)
