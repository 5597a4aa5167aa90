# uav_explorer — the commands a user types (the README lists them). Everything runs `setup` first, which is
# idempotent: Debian packages, the virtual environment, the catkin workspace build.
SHELL := /bin/bash
.DEFAULT_GOAL := help
TOP := $(abspath $(dir $(lastword $(MAKEFILE_LIST))))
VENV := $(TOP)/.venv
WS := $(TOP)/.ws
ENV := source $(TOP)/env.sh &&
ARGS ?=

.PHONY: help setup setup-now apt venv build demo test unit rostest run sweep bench profile clean

help:
	@echo "make demo   one full trial, headless (set-up first if needed)"
	@echo "make test   every unit test and rostest (set-up first if needed)"
	@echo "make unit   the fast tier: unit tests that start no process (under a minute)"
	@echo "make setup  Debian packages, venv, catkin workspace (idempotent)"
	@echo "make run ARGS='world:=... strategy:=... seed:=... duration:=... out:=...' (exit 0 only for an ok trial)"
	@echo "make bench  the benchmarks under bench/"
	@echo "make profile  where one full trial's CPU goes (per process, py-spy's top functions)"

# one set-up at a time (two `make run` in two terminals): the second waits, then finds nothing to do
setup:
	@mkdir -p $(WS) && flock $(WS)/.setup.lock $(MAKE) --no-print-directory setup-now

setup-now: apt venv build

# Debian packages: only when one is missing (apt-get update once, then install).
apt:
	@missing=$$(dpkg-query -W -f='$${Package} $${Status}\n' $$(grep -v '^#' $(TOP)/deps/debian-packages.txt) 2>/dev/null \
	    | awk '$$NF!="installed"{print $$1}'; \
	  for p in $$(grep -v '^#' $(TOP)/deps/debian-packages.txt); do dpkg-query -W $$p >/dev/null 2>&1 || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "setup: installing Debian packages: $$(echo $$missing | tr '\n' ' ')"; \
	  export DEBIAN_FRONTEND=noninteractive; apt-get update -q && \
	  apt-get install -y -q --no-install-recommends $$(grep -v '^#' $(TOP)/deps/debian-packages.txt); \
	fi

# The venv comes from Debian's interpreter (rospy lives there), with its site packages visible.
$(VENV)/.requirements: $(TOP)/requirements.txt
	@[ -x $(VENV)/bin/python ] || /usr/bin/python3 -m venv --system-site-packages $(VENV)
	$(VENV)/bin/pip install -q --disable-pip-version-check -r $(TOP)/requirements.txt
	@cp $(TOP)/requirements.txt $@

# Dask reads $(VENV)/etc/dask/*.yaml in every process started from the venv (workers included).
$(VENV)/etc/dask/uav_explorer.yaml: $(VENV)/.requirements
	@mkdir -p $(@D) && ln -sfn $(TOP)/config/dask.yaml $@

venv: apt $(VENV)/.requirements $(VENV)/etc/dask/uav_explorer.yaml

# catkin workspace in an ignored folder (deps/build_workspace.sh): its package folder holds a link to
# each top-level entry of this checkout (not one link to the checkout itself: rosrun searches the
# package folder following links, and would find the workspace's own copies of every script inside it),
# and catkin_make runs only when an input of the build changed.
build: venv
	@bash $(TOP)/deps/build_workspace.sh $(TOP) $(WS) $(VENV)

DEMO_OUT := $(TOP)/results/demo
demo: setup
	@mkdir -p $(TOP)/results; $(ENV) start=$$(date +%s); rosrun uav_explorer trial out:=$(DEMO_OUT) overwrite:=true $(ARGS) \
	  2>&1 | tee $(DEMO_OUT).log | sed -u -n -e 's/^trial: running /demo: one trial, headless: /p' -e 's/.*\]: progress: /demo: /p' || true; \
	  echo "demo: wall time $$(( $$(date +%s) - start )) s (log: $(DEMO_OUT).log)"; \
	  if [ -f $(DEMO_OUT)/summary.json ]; then cat $(DEMO_OUT)/summary.json; \
	    echo "demo: files in $(DEMO_OUT): $$(ls $(DEMO_OUT) | tr '\n' ' ')"; \
	    [ ! -f $(DEMO_OUT)/overview.png ] || echo "demo: a picture of the trial: $(DEMO_OUT)/overview.png"; \
	    grep -q '"status": "ok"' $(DEMO_OUT)/summary.json; \
	  else tail -30 $(DEMO_OUT).log; echo "demo: no summary was written"; exit 1; fi

test: setup
	@$(ENV) bash $(TOP)/test/run_all.sh

unit: setup
	@$(ENV) python -m pytest -q -m "not integration" $(TOP)/test/unit

rostest: setup
	@$(ENV) bash $(TOP)/test/run_all.sh --rostest-only

# the trial command: experiment.launch, refused before it starts on a bad argument, and an exit
# code a script can trust (0 ok, 1 failed, 2 refused, 130 stopped)
run: setup
	@$(ENV) rosrun uav_explorer trial $(ARGS)

sweep: setup
	@$(ENV) rosrun uav_explorer sweep $(ARGS)

BENCHES := sim_rtf mapping_grid octomap_insert replan trial bag sweep cores
bench: setup
	@$(ENV) for b in $(BENCHES); do python $(TOP)/bench/$$b.py || exit 1; done

profile: setup
	@$(ENV) python $(TOP)/bench/profile_trial.py $(ARGS)

clean:
	rm -rf $(WS)
# (The workspace folder starts with a dot: roslaunch's resource search skips dot-folders, so it does
# not find every launch file again through the workspace's link back to this checkout.)
