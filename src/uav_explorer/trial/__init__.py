"""One trial as a command a script can trust: ``rosrun uav_explorer trial world:=... seed:=...``.

The parts: ``interface`` (what experiment.launch declares: the arguments and their defaults), ``args``
(the arguments checked before anything runs), ``processes`` (Linux process control), ``launch_log``
(what roslaunch's output says), ``outcome`` (the summary a trial ends with, the exit code) and
``command`` (the command itself).
"""
