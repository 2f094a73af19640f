# The two commands of the README: `make demo` and `make test`.
# Both create/refresh .venv (Python 3.11) and install everything, ROS 2 wheels included;
# a stamp file makes them quick when nothing changed.
# demo, teach, gpsr and learn-demo pass ARGS on to their script: make demo ARGS="--keep-inspector".

PYTHON ?= python3.11
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
# DDS traffic stays on this machine.
export ROS_AUTOMATIC_DISCOVERY_RANGE := LOCALHOST
# Flags for the demo scripts, given on make's command line (an ARGS in the environment is ignored).
ARGS   :=

.PHONY: demo teach gpsr learn-demo core-demo test lint bench venv system-deps clean

venv: $(STAMP)

$(STAMP): setup.py setup.cfg package.xml Makefile
	@(command -v dot && command -v chromium) >/dev/null 2>&1 || $(MAKE) --no-print-directory system-deps
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip setuptools wheel
	$(BIN)/python -m pip install --quiet numpy
	$(BIN)/python -m pip install --quiet -e ".[ros,sim,learn,dev,inspector]"
	@touch $(STAMP)

# Graphviz renders graphs to SVG/PNG; espeak-ng gives the simulated Pepper a voice; Chromium
# runs the inspector's browser test (tests/inspector).
system-deps:
	@if command -v apt-get >/dev/null 2>&1 && [ "$$(id -u)" = 0 ]; then \
	  (apt-get install -y -qq graphviz espeak-ng chromium >/dev/null 2>&1 || \
	   (apt-get update -qq >/dev/null && apt-get install -y -qq graphviz espeak-ng chromium >/dev/null)) || \
	  echo "warning: could not install graphviz/espeak-ng/chromium; rendering falls back to DOT text"; \
	else echo "note: install graphviz (and espeak-ng, chromium) for SVG/PNG rendering, speech and the browser test"; fi

# The main demo: the matching game on the Pepper-like, Baxter-like and TIAGo-like robots (§4.1).
demo: $(STAMP)
	$(BIN)/python examples/matching_game_demo.py --out out $(ARGS)

# Teaching the Pepper-like robot by dialogue over ROS (thesis §5.2).
teach: $(STAMP)
	$(BIN)/python examples/teach_pepper_demo.py --out out $(ARGS)

# GPSR in simulation (§4.2): a seeded episode, three generated commands and a stuck case, on
# every robot that can play it (Pepper-like, then TIAGo-like) with the same graph files.
gpsr: $(STAMP)
	$(BIN)/python examples/gpsr_demo.py --out out --all-robots $(ARGS)

# A learned TAIG on a robot (issue 21 item 6): CQI learns the three-stage key-door task, the
# tree becomes a three-loop TAIG (rendered), and the executor runs it over ROS on the simulated
# Pepper-like robot's base; out/learn_demo/ holds the TAIG, its picture and the robot's path.
learn-demo: $(STAMP)
	$(BIN)/python examples/learn_demo.py --out out/learn_demo $(ARGS)

# The core demo without ROS: Appendix B QuickStart and the Figure 5.4 dialogue in-process.
core-demo: $(STAMP)
	$(BIN)/python examples/core_demo.py

test: $(STAMP)
	$(BIN)/python -m pytest

lint: $(STAMP)
	$(BIN)/ruff check .

bench: $(STAMP)
	$(BIN)/python benchmarks/executor_bench.py
	$(BIN)/python benchmarks/preempt_bench.py
	$(BIN)/python benchmarks/ros_bench.py
	$(BIN)/python benchmarks/inspector_bench.py
	$(BIN)/python benchmarks/halt_bench.py
	$(BIN)/python benchmarks/sim_bench.py
	$(BIN)/python benchmarks/env_bench.py
	$(BIN)/python benchmarks/learning_bench.py
	$(BIN)/python benchmarks/gpsr_bench.py
	$(BIN)/python benchmarks/gpsr_task_bench.py --commands 30 --seed 1

clean:
	rm -rf $(VENV) out build install log .pytest_cache
