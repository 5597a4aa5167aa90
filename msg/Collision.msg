# A contact of the quadrotor body with anything but its resting touch-down at the start.
Header header                  # stamp: sim time of the first contact of this event; frame_id: world
string other                   # name of the body touched (a world object, a wall, the floor)
geometry_msgs/Point position   # [m] contact point on the quadrotor
uint32 count                   # collision events so far in this trial (this one included)
