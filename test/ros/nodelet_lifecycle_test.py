#!/usr/bin/env python3
"""rostest: bad models at start-up are reported and change nothing else; unloading and
reloading nodelets (while they process, and while their model still loads) never crashes the
manager they share with a healthy nodelet."""

import sys
import time
import unittest
import xmlrpc.client

import rosgraph
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticStatus
from nodelet.srv import NodeletLoad, NodeletUnload
from sensor_msgs.msg import CameraInfo, Image
from stairnet_ros.msg import StairModel

import stairnet_rostest as rt

RGB, DEPTH, INFO = "/life/rgb", "/life/depth", "/life/depth_info"
FRAME = "life_camera_optical_frame"
W, H = 320, 240
MANAGER = "/manager"
CYCLED = "/cycled"


def argument(name, default):
    argv = rospy.myargv(sys.argv)
    return argv[argv.index(name) + 1] if name in argv else default


def good_frame(stamp):
    info = rt.camera_info(W, H, 300.0, stamp, FRAME)
    return {RGB: rt.image_message(rt.stair_like_rgb(W, H), "rgb8", stamp, FRAME),
            DEPTH: rt.image_message(rt.depth_ramp_mm(W, H), "16UC1", stamp, FRAME),
            INFO: info}


def manager_pid():
    """The manager's process id, None when it is not running (or not answering)."""
    try:
        uri = rosgraph.Master("/nodelet_lifecycle_test").lookupNode(MANAGER)
        code, _, pid = xmlrpc.client.ServerProxy(uri).getPid("/nodelet_lifecycle_test")
        return pid if code == 1 else None
    except Exception:  # noqa: BLE001 - any failure means "not reachable"
        return None


class NodeletLifecycleTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("nodelet_lifecycle_test")
        cls.data_dir = argument("--data-dir", "/tmp")
        cls.diagnostics = rt.DiagnosticsWatcher()
        cls.healthy = rt.Collector("/healthy/stair_model", StairModel)
        cls.publisher = rt.FramePublisher({RGB: Image, DEPTH: Image, INFO: CameraInfo})
        cls.publisher.use("good", good_frame)
        rospy.wait_for_service(MANAGER + "/load_nodelet", 30)
        cls.load = rospy.ServiceProxy(MANAGER + "/load_nodelet", NodeletLoad)
        cls.unload = rospy.ServiceProxy(MANAGER + "/unload_nodelet", NodeletUnload)
        cls.pid = rt.wait_until(manager_pid, 30)
        assert cls.pid, "the manager is not running"

    def assert_healthy_processes_new_frames(self, context):
        self.assertEqual(manager_pid(), self.pid, "the manager died (%s)" % context)
        published_before = set(self.publisher.stamps_of("good"))
        fresh = rt.wait_until(lambda: self.healthy.stamps() & (
            self.publisher.stamps_of("good") - published_before), 30)
        self.assertTrue(fresh, "the healthy nodelet stopped processing (%s); diagnostics: %s"
                        % (context, self.diagnostics.describe("healthy")))

    def test_1_bad_models_are_reported(self):
        missing = self.data_dir + "/no_such_model.onnx"
        for node, texts in (
                ("missing_model", [missing, "does not exist"]),
                ("not_onnx_model", ["package.xml", "cannot load model"]),
                ("wrong_shape_model", ["tiny_wrong_shape.onnx", "cannot load model"])):
            for text in texts:
                status = self.diagnostics.wait_for(node + ": model", DiagnosticStatus.ERROR,
                                                   text, 60)
                self.assertIsNotNone(status, "%s: no ERROR naming %r; got %s" % (
                    node, text, self.diagnostics.describe(node)))
            # The nodelet stays loaded (its outputs stay advertised by the manager).
            self.assertIn("/%s/stair_model" % node, [
                topic for topic, nodes in rosgraph.Master("/t").getSystemState()[0]
                if MANAGER in nodes])
        self.assert_healthy_processes_new_frames("after the bad models")

    def load_cycled(self):
        remaps = {"/rgb/image": RGB, "/depth/image": DEPTH, "/depth/camera_info": INFO}
        response = self.load(CYCLED, "stairnet_ros/StairNetNodelet", list(remaps.keys()),
                             list(remaps.values()), [], "")
        self.assertTrue(response.success, "could not load %s" % CYCLED)

    def unload_cycled(self):
        self.assertTrue(self.unload(CYCLED).success, "could not unload %s" % CYCLED)

    def test_2_unload_while_processing(self):
        listener = rt.Collector(CYCLED + "/stair_model", StairModel)
        for cycle in range(3):
            listener.clear()
            since = set(self.publisher.stamps_of("good"))
            self.load_cycled()
            processing = rt.wait_until(lambda: listener.stamps() & (
                self.publisher.stamps_of("good") - since), 30)
            self.assertTrue(processing, "cycle %d: the reloaded nodelet processed nothing" % cycle)
            self.unload_cycled()  # frames keep arriving: its callbacks and worker are busy
            self.assert_healthy_processes_new_frames("unload %d while processing" % cycle)
        listener.unregister()

    def test_3_unload_while_the_model_loads(self):
        listener = rt.Collector(CYCLED + "/stair_model", StairModel)
        for cycle in range(3):
            self.load_cycled()
            time.sleep(0.05 * cycle)  # at once, and a little later
            self.unload_cycled()
        self.assert_healthy_processes_new_frames("unload during model loading")
        listener.unregister()

    def test_4_unload_without_subscribers(self):
        self.load_cycled()
        status = self.diagnostics.wait_for("cycled: model", DiagnosticStatus.OK, "loaded", 30,
                                           since=time.time())
        self.assertIsNotNone(status, self.diagnostics.describe("cycled"))
        self.unload_cycled()
        self.assert_healthy_processes_new_frames("unload while idle")


if __name__ == "__main__":
    rostest.rosrun("stairnet_ros", "nodelet_lifecycle", NodeletLifecycleTest, sys.argv)
