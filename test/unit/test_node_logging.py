"""The ROS-free modules' warnings reach rospy (screen and /rosout), not only the log file."""
import logging

import rospy

from uav_explorer.ros import common


def test_package_warnings_go_through_rospy(monkeypatch):
    said = []
    for level in ('logerr', 'logwarn', 'loginfo', 'logdebug'):
        monkeypatch.setattr(rospy, level, lambda text, _level=level: said.append((_level, text)))
    log = common.route_package_logging()
    try:
        logging.getLogger('uav_explorer.planning.strategies.predefined').warning('skipping waypoint %d', 3)
        logging.getLogger('uav_explorer.mapping.grid').error('bad %s', 'map')
        logging.getLogger('uav_explorer.mapping.octomap_merge').debug('flush: %d scans', 40)  # below INFO: dropped
        logging.getLogger('somebody_else').warning('not ours')
        common.route_package_logging()  # a second call adds no second handler
        logging.getLogger('uav_explorer.core.world').info('loaded')
    finally:
        log.handlers = [h for h in log.handlers if not isinstance(h, common.RosoutHandler)]
        log.propagate = True
    assert said == [('logwarn', 'predefined: skipping waypoint 3'), ('logerr', 'grid: bad map'),
                    ('loginfo', 'world: loaded')]
