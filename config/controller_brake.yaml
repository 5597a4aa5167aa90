# Loaded over config/controller.yaml by experiment.launch brake:=true (make sweep ... --brake):
# the controller hovers before a plan that turns it round at speed near an obstacle
# (controller.ReversalBrake). Without it, a turn-back beside a pillar carried the frame's corner
# into pillar_9 on pillar_hall/random_walk/0 (README, "The new-world study").
brake_speed: 0.8             # [m/s]
