#!/usr/bin/env python3
"""Benchmark: the size of run.bag of one trial (experiment.launch record:=true; single_target,
frontier_random, seed 0, 570 s by default; target <= 150 MB) and what is in it, topic by topic, under
the names `rosbag info` shows.

    python bench/bag.py [DURATION]
"""
import os
import subprocess
import sys
import tempfile

import rosbag

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from bench.launching import free_port  # noqa: E402
from bench.machine import describe  # noqa: E402


def main(duration=570.0):
    print(describe())
    out = os.path.join(tempfile.mkdtemp(prefix='uav_explorer_bag_'), 'trial')
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI='http://127.0.0.1:%d' % port)
    subprocess.run(['roslaunch', '-p', str(port), 'uav_explorer', 'experiment.launch', 'out:=' + out,
                    'duration:=%g' % duration, 'record:=true'], env=env, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    path = os.path.join(out, 'run.bag')
    size = os.path.getsize(path)
    with rosbag.Bag(path) as bag:
        info = bag.get_type_and_topic_info().topics
        raw = {}
        for topic, msg, _ in bag.read_messages(raw=True):
            raw[topic] = raw.get(topic, 0) + len(msg[1])
        compression = bag.get_compression_info()
    print('bag of a %g s trial (single_target, frontier_random, seed 0): %.1f MB on disk (target <= 150 MB), '
          '%s compression, %.1f MB of messages before it' % (duration, size / 1e6, compression.compression,
                                                              sum(raw.values()) / 1e6))
    for topic in sorted(info, key=lambda t: -raw.get(t, 0)):
        print('  %-28s %7d messages, %8.1f MB uncompressed' % (topic, info[topic].message_count,
                                                              raw.get(topic, 0) / 1e6))


if __name__ == '__main__':
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 570.0)
