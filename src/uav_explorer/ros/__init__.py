"""Thin ROS node wrappers: parameters, topics, conversions; the work is elsewhere."""
import warnings

# Our publishers are synchronous on purpose (queue_size=None): with a queue, rospy drops the oldest
# message when a subscriber lags, and a dropped scan would make a trial depend on machine speed.
warnings.filterwarnings('ignore', message='The publisher should be created with an explicit keyword argument',
                        category=SyntaxWarning)
