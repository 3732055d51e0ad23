# kine: the README's two commands. Both install what is missing (Debian packages and npm
# only), configure and build Release into build/, then run the demo or the whole test suite.
# make demo installs and builds only the CLI (scripts/install-deps.sh demo, target kine_cli);
# make test the rest too (install-deps.sh test: the tests, benchmarks and fixture tools).
BUILD_DIR ?= build
MAKEFLAGS += --no-print-directory
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?=

.PHONY: all deps deps-demo configure build test demo pictures bench sanitize fuzz clean fixtures

all: build

deps:
	@bash scripts/install-deps.sh test

deps-demo:
	@bash scripts/install-deps.sh demo

CONFIGURE = cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release -DKINE_WARNINGS_AS_ERRORS=ON

configure: deps
	@$(CONFIGURE) -DKINE_BUILD_TESTS=ON -DKINE_BUILD_BENCH=ON $(CMAKE_FLAGS) > $(BUILD_DIR).configure.log 2>&1 || (cat $(BUILD_DIR).configure.log; exit 1)

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

# A build/ configured already (by make test) is kept as it is; a fresh one gets only the CLI.
demo: deps-demo
	@test -f $(BUILD_DIR)/CMakeCache.txt || $(CONFIGURE) -DKINE_BUILD_TESTS=OFF -DKINE_BUILD_BENCH=OFF $(CMAKE_FLAGS) > $(BUILD_DIR).configure.log 2>&1 || (cat $(BUILD_DIR).configure.log; exit 1)
	@cmake --build $(BUILD_DIR) -j $(JOBS) --target kine_cli
	@./$(BUILD_DIR)/kine demo

# The README's pictures (docs/images), from the demo's seeded run: regenerate after a change
# to learning, baking or drawing, and commit them.
pictures: build
	@./$(BUILD_DIR)/kine demo --out $(BUILD_DIR)/pictures > /dev/null
	@mkdir -p docs/images
	@cp $(BUILD_DIR)/pictures/strip.png docs/images/door-strip.png
	@cp $(BUILD_DIR)/pictures/curve.svg docs/images/door-curve.svg
	@./$(BUILD_DIR)/kine learn --scene scenes/furnished.json --out $(BUILD_DIR)/pictures/furnished > /dev/null
	@./$(BUILD_DIR)/kine render $(BUILD_DIR)/pictures/furnished/action.json -o docs/images/furnished-strip.png --frames 4 --size 1400x450 > /dev/null
	@./$(BUILD_DIR)/kine learn --task grab --scene scenes/grab.json --control ik --out $(BUILD_DIR)/pictures/grab > /dev/null
	@cp $(BUILD_DIR)/pictures/grab/curve.svg docs/images/grab-curve.svg
	@./$(BUILD_DIR)/kine render $(BUILD_DIR)/pictures/grab/action.json -o docs/images/grab-strip.png --view side --frames 5 --size 1500x420 > /dev/null
	@echo "wrote docs/images/door-strip.png, door-curve.svg, furnished-strip.png, grab-strip.png and grab-curve.svg"

bench: build
	@./$(BUILD_DIR)/kine_bench

# The whole test suite again, built with AddressSanitizer and UBSan into build-asan/
# (RelWithDebInfo, so reports have lines). Any report fails its test: ASan and UBSan abort
# on the first error, LeakSanitizer reports leaks at exit (but for fontconfig's caches:
# tools/sanitize/lsan.supp).
SANITIZE_DIR ?= build-asan
SANITIZE_OPTIONS = ASAN_OPTIONS=abort_on_error=1:halt_on_error=1:detect_leaks=1:detect_stack_use_after_return=1:strict_string_checks=1:check_initialization_order=1:detect_invalid_pointer_pairs=0 \
                   UBSAN_OPTIONS=halt_on_error=1:abort_on_error=1:print_stacktrace=1 \
                   LSAN_OPTIONS=suppressions=$(CURDIR)/tools/sanitize/lsan.supp:print_suppressions=0
# ctest -E pattern of tests left to the Release run (docs/fuzzing.md): the two body-grid sweeps,
# which learn and search every shipped door at the ends of the height range (over 300 s each
# under ASan; the code they run is run sanitized by the other BodyGrid and Foreign tests).
SANITIZE_EXCLUDE ?= BodyGrid.EveryHeightSolvesEveryControlOnTheShippedDoors|BodyGrid.LearnedActionsSolveAtTheTallest

sanitize: deps
	@cmake -S . -B $(SANITIZE_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DKINE_SANITIZE=ON -DKINE_BUILD_BENCH=OFF $(CMAKE_FLAGS) > $(SANITIZE_DIR).configure.log 2>&1 || (cat $(SANITIZE_DIR).configure.log; exit 1)
	@cmake --build $(SANITIZE_DIR) -j $(JOBS)
	@cd $(SANITIZE_DIR) && $(SANITIZE_OPTIONS) ctest --output-on-failure -j $(JOBS) $(if $(SANITIZE_EXCLUDE),-E '$(SANITIZE_EXCLUDE)')

# libFuzzer targets (tools/fuzz, docs/fuzzing.md) built with clang into build-fuzz/, each run
# for FUZZ_SECONDS (FUZZ_TARGETS to choose); seeds come from tests/data and from files
# build/kine writes. Not part of make test: it installs clang itself.
FUZZ_DIR ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_TARGETS ?=

fuzz: configure
	@bash scripts/install-deps.sh fuzz
	@cmake --build $(BUILD_DIR) -j $(JOBS) --target kine_cli
	@cmake -S . -B $(FUZZ_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 -DKINE_FUZZ=ON \
	  -DKINE_BUILD_TESTS=OFF -DKINE_BUILD_TOOLS=OFF -DKINE_BUILD_BENCH=OFF > $(FUZZ_DIR).configure.log 2>&1 || (cat $(FUZZ_DIR).configure.log; exit 1)
	@cmake --build $(FUZZ_DIR) -j $(JOBS)
	@bash tools/fuzz/run.sh $(FUZZ_DIR) $(BUILD_DIR)/kine $(FUZZ_SECONDS) $(FUZZ_TARGETS)

clean:
	@rm -rf $(BUILD_DIR) $(BUILD_DIR).configure.log $(SANITIZE_DIR) $(SANITIZE_DIR).configure.log $(FUZZ_DIR) $(FUZZ_DIR).configure.log

# Fixtures of foreign conventions written by the foreign tools themselves (tests/data/foreign/
# README.md): Blender's own glTF and BVH exporters (Debian's blender, run headless), three.js's
# GLTFExporter in node, `assimp export`; then checks each against its truth with three.js and
# Assimp. Installs blender, python3-numpy (Blender's glTF exporter needs it) and assimp-utils
# when missing. Commit what it rewrites; make test needs none of these tools.
FIXTURES_DIR ?= tests/data/foreign
FIXTURES_PACKAGES = blender python3-numpy assimp-utils

fixtures:
	@missing=""; for p in $(FIXTURES_PACKAGES); do dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; done; \
	  command -v node >/dev/null 2>&1 && command -v npm >/dev/null 2>&1 || missing="$$missing nodejs npm"; \
	  if [ -n "$$missing" ]; then echo "fixtures: installing$$missing"; export DEBIAN_FRONTEND=noninteractive; apt-get update -q && apt-get install -y -q $$missing; fi
	@[ -f tools/view/node_modules/three/package.json ] || npm ci --prefix tools/view --no-audit --no-fund --loglevel=error
	@log=$$(mktemp); blender -b --factory-startup --python-exit-code 1 --python $(FIXTURES_DIR)/make_blender_rigs.py -- $(FIXTURES_DIR) > $$log 2>&1 \
	  || { cat $$log; rm -f $$log; exit 1; }; grep -E '^(wrote|Blender) ' $$log; rm -f $$log
	@node $(FIXTURES_DIR)/make_three_rig.mjs $(FIXTURES_DIR)
	@node $(FIXTURES_DIR)/make_assimp.mjs $(FIXTURES_DIR)
	@node $(FIXTURES_DIR)/check_fixtures.mjs $(FIXTURES_DIR)
