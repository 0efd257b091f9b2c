# The two commands of the README, plus conveniences. Each target installs what is missing
# (scripts/install_deps.sh does nothing when all is there) and builds before it runs.
PRESET ?= release
BUILD  := build/$(PRESET)
DETFRAC := $(BUILD)/apps/detfrac
CASE ?= cases/chao_2in.toml
OUT  ?= out/$(basename $(notdir $(CASE)))
# A partial deck merged over CASE (detfrac run --with), e.g. WITH=cases/partial/release_set_140k.toml
WITH ?=

.PHONY: deps build run test test-asan chao clean docs

deps:
	@bash scripts/install_deps.sh

build: deps
	@cmake --preset $(PRESET) >/dev/null
	@cmake --build --preset $(PRESET)

run: build
	@$(DETFRAC) run $(CASE) $(if $(WITH),--with $(WITH)) --out $(OUT)
	@echo "results: $(abspath $(OUT))  (open particles.pvd in ParaView; pictures *.png)"

# Unit tests in parallel, then the verification and regression tests two at a time on one OpenMP thread
# each: most are single-threaded or command-line runs on --threads 1, so one at a time left a core idle (a
# clean-clone CI of session 14 took 1,343 s that way against 906 s two at a time), and two runs of two
# threads each would oversubscribe the two cores. The longest start first (their COST, tests/CMakeLists.txt).
test: build
	@ctest --test-dir $(BUILD) --output-on-failure -L unit -j2
	@OMP_NUM_THREADS=1 ctest --test-dir $(BUILD) --output-on-failure -L 'verification|regression' -j2

test-asan:
	@$(MAKE) test PRESET=asan

chao: build
	@for c in 1 2 3; do $(DETFRAC) run cases/chao_$${c}in.toml --out out/chao_$${c}in || exit $$?; done

docs: build
	@$(DETFRAC) deck-doc > docs/deck.md

clean:
	rm -rf build out
