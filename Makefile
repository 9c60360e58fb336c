# The two commands of the README, each doing its own set-up (packages, configure, build) when needed.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all run test build deps configure bench clean

all: build

deps:
	@scripts/install-deps.sh

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

configure: $(BUILD)/CMakeCache.txt

build: deps configure
	cmake --build $(BUILD) -j $(JOBS)

# The main job. Until the referee issue lands: the server with one in-process standing robot for 10 s.
run: build
	./$(BUILD)/kicklab server --sync --inprocess stand --duration 10

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

bench: build
	./$(BUILD)/kicklab bench sim --json

clean:
	rm -rf $(BUILD)
