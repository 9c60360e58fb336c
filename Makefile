# The two commands of the README, each doing its own set-up (packages, configure, build) when needed.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all run test build deps configure bench optimize-kick optimize-walk clean

all: build

deps:
	@scripts/install-deps.sh

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

configure: $(BUILD)/CMakeCache.txt

build: deps configure
	cmake --build $(BUILD) -j $(JOBS)

# The main job: one full game (2 x 300 s, exact physics) between two built-in teams, printing the score, the
# goals and the replay path (runs/match-<left>-vs-<right>-s<seed>/replay.log.gz): kicklab's team play, the
# strategy "final" against "allball" (data/formations/). E.g. `make run RUN_RIGHT=stand RUN_PHYSICS=fast
# RUN_SEED=3`.
RUN_LEFT ?= final
RUN_RIGHT ?= allball
RUN_PHYSICS ?= exact
RUN_SEED ?= 0
run: build
	./$(BUILD)/kicklab match --left $(RUN_LEFT) --right $(RUN_RIGHT) --physics $(RUN_PHYSICS) --seed $(RUN_SEED)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

bench: build
	./$(BUILD)/kicklab bench sim --json

# Jouandeau & Hugel's Table IV on kicklab's simulator: the expert kick, C1, C2 (from C1's result) and C3,
# each 1000 iterations of the evolution, then 50 test kicks of each; prints the table beside the paper's and
# the folder (runs/kick-table4-...) with Figs. 3-6, table4.csv and results.json. E.g.
# `make optimize-kick KICK_ARGS="--iterations 300 --jobs 2"`.
KICK_ARGS ?=
optimize-kick: build
	./$(BUILD)/kicklab experiment kick-table4 $(KICK_ARGS)

# UT Austin Villa's walk progression (Fig. 2): goToTarget, sprint, positioning by CMA-ES for robot type 0 within
# 12 h, then each set timed over 10 s from standstill beside the paper's 0.64 / 0.71 m/s; prints the folder
# (runs/walk-progression-...) with the learned sets. E.g. `make optimize-walk WALK_ARGS="--budget 2h --games 10"`.
WALK_ARGS ?= --budget 12h
optimize-walk: build
	./$(BUILD)/kicklab experiment walk-progression $(WALK_ARGS)

clean:
	rm -rf $(BUILD)
