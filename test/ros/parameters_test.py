#!/usr/bin/env python3
"""rostest: the parameters a node started without config/stairnet.yaml uses (it writes every
value in force back to the parameter server) equal the YAML's; renamed switches still work."""

import os
import sys
import time
import unittest

import rospkg
import rospy
import rostest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "python"))
from parameter_sources import reconfigure_parameters, yaml_parameters  # noqa: E402

LAST_STARTUP_PARAMETER = "track_min_hits"  # read last: the node has read them all


def wait_for(name, timeout=30.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if rospy.has_param(name):
            return
        time.sleep(0.1)
    raise AssertionError(f"{name} never appeared on the parameter server")


class Parameters(unittest.TestCase):
    def test_code_defaults_equal_the_yaml(self):
        wait_for("/defaults/" + LAST_STARTUP_PARAMETER)
        wait_for("/defaults/linker_confidence")  # dynamic_reconfigure's, from cfg/StairNet.cfg
        in_force = rospy.get_param("/defaults")
        package = rospkg.RosPack().get_path("stairnet_ros")
        for name, documented in yaml_parameters().items():
            self.assertIn(name, in_force, f"the node does not read ~{name}")
            if name == "model_path":
                documented = documented.replace("$(find stairnet_ros)", package)
                self.assertEqual(os.path.realpath(in_force[name]), os.path.realpath(documented))
            elif isinstance(documented, float):
                self.assertAlmostEqual(in_force[name], documented, places=6, msg=name)
            else:
                self.assertEqual(in_force[name], documented, name)
        reconfigurable = set(reconfigure_parameters())
        undocumented = set(in_force) - set(yaml_parameters()) - reconfigurable - {"groups"}
        self.assertEqual(undocumented, set(), "parameters the node reads but the YAML lacks")

    def test_renamed_switches_keep_their_effect(self):
        wait_for("/renamed/" + LAST_STARTUP_PARAMETER)
        self.assertIs(rospy.get_param("/renamed/enable_cloud_filter"), True)
        self.assertIs(rospy.get_param("/renamed/enable_tracking"), False)
        self.assertIs(rospy.get_param("/defaults/enable_cloud_filter"), False)

    def test_invalid_foothold_margins_at_start_up_are_refused(self):
        wait_for("/bad_footholds/linker_confidence")  # started: dynamic_reconfigure is up
        self.assertAlmostEqual(rospy.get_param("/bad_footholds/foothold_front_margin"), 0.04)
        self.assertAlmostEqual(rospy.get_param("/bad_footholds/foothold_sigma_k"), 2.0)
        self.assertAlmostEqual(rospy.get_param("/bad_footholds/foothold_back_margin"), 0.03)


if __name__ == "__main__":
    rospy.init_node("parameters_test")
    rostest.rosrun("stairnet_ros", "parameters", Parameters)
