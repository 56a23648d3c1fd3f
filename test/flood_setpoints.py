# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Test helper (test_faults.py): publish attitude/setpoint as fast as asked for a while,
then print how many were sent.   python flood_setpoints.py --rate 10000 --seconds 2"""
import argparse
import math
import time

import rclpy
from rclpy.qos import QoSProfile
from sensor_msgs.msg import JointState


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--rate", type=float, required=True)
    p.add_argument("--seconds", type=float, required=True)
    p.add_argument("--rx", type=float, default=0.0)
    p.add_argument("--rz", type=float, default=0.0)
    p.add_argument("--subscribers", type=int, default=1, help="wait until this many match")
    a = p.parse_args()
    rclpy.init()
    node = rclpy.create_node("setpoint_flood")
    pub = node.create_publisher(JointState, "attitude/setpoint", QoSProfile(depth=10))
    t_end = time.monotonic() + 10.0
    while pub.get_subscription_count() < a.subscribers and time.monotonic() < t_end:
        time.sleep(0.01)
    time.sleep(0.2)                      # matched both ways
    msg = JointState(name=["rx", "rz"], position=[math.radians(a.rx), math.radians(a.rz)])
    sent, t0 = 0, time.monotonic()
    period = 1.0 / a.rate
    while True:
        now = time.monotonic()
        if now - t0 >= a.seconds:
            break
        due = int((now - t0) / period) + 1
        while sent < due:
            msg.header.stamp = node.get_clock().now().to_msg()
            pub.publish(msg)
            sent += 1
    print(sent, flush=True)
    node.destroy_node()
    rclpy.shutdown()


if __name__ == "__main__":
    main()
