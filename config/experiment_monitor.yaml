# experiment_monitor node. Its defaults (the node reads every key a launch file does not set from here); experiment.launch passes its args for out, overwrite,
# duration, world, strategy, seed and nbv_params.
out: results/trial
overwrite: false
duration: 570.0              # [s] sim time (the paper's trials)
world: single_target
strategy: frontier_random
seed: 0
brake: auto                  # the cluttered-world settings, recorded in the summary when on
nbv_params: ''               # experiment.launch passes its nbv_params:= file, recorded in summary.json
tol: 0.10                    # [m] scoring tolerance (docs/design.md, "Metrics")
density: 400.0               # [1/m^2] samples on the true surfaces
map_resolution: 0.05         # [m] octomap_server's resolution
recon_density: 1000.0        # [1/m^2] for the reconstruction scores: 3 cm apart, under the smaller tau (5 cm)
stall_timeout: 120.0         # [s] wall; generous, a loaded machine must not fail a trial
service_timeout: 30.0        # [s] wall, for octomap_server/save_map to appear
save_timeout: 180.0          # [s] wall, for its answer (octomap_server waits up to 120 s for the last clouds)
progress_period: 30.0        # [s] sim time between progress lines (0: none)
watch_period: 1.0            # [s] wall between checks that the trial's nodes are alive (0: none)
