# kine: the README's two commands. Both install what is missing (Debian packages and npm
# only), configure and build Release into build/, then run the demo or the whole test suite.
BUILD_DIR ?= build
MAKEFLAGS += --no-print-directory
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?=

.PHONY: all deps configure build test demo bench clean

all: build

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release -DKINE_WARNINGS_AS_ERRORS=ON $(CMAKE_FLAGS) > $(BUILD_DIR).configure.log 2>&1 || (cat $(BUILD_DIR).configure.log; exit 1)

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

demo: build
	@./$(BUILD_DIR)/kine demo

bench: build
	@./$(BUILD_DIR)/kine_bench

clean:
	@rm -rf $(BUILD_DIR) $(BUILD_DIR).configure.log
