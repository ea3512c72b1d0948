# froth: the user's entry point. Every target installs what is missing and builds first.
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
GENERATOR := $(shell command -v ninja >/dev/null 2>&1 && echo "-G Ninja")
DB ?= froth.db
DEMO_CAMPAIGN ?= campaigns/figure10-quick.json

.PHONY: setup configure build demo test clean

setup:
	@bash scripts/setup.sh

configure: setup
	@if [ ! -f $(BUILD_DIR)/CMakeCache.txt ]; then \
	  cmake -S . -B $(BUILD_DIR) $(GENERATOR) -DCMAKE_BUILD_TYPE=Release -DFROTH_BUILD_TESTS=ON; \
	fi

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

demo: build
	./$(BUILD_DIR)/froth sweep $(DEMO_CAMPAIGN) --db $(DB)
	./$(BUILD_DIR)/froth table $$(basename $(DEMO_CAMPAIGN) .json) --db $(DB)

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

clean:
	rm -rf $(BUILD_DIR)
